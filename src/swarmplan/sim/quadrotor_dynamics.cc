#include "swarmplan/sim/quadrotor_dynamics.h"

#include <algorithm>
#include <cmath>

#include "swarmplan/common/check.h"
#include "swarmplan/sim/so3.h"

namespace swarmplan::sim {
namespace {

/// s + h * d, the RK4 stage state (its rotation is not re-projected: stages are transient).
QuadState addScaled(const QuadState& s, const QuadStateDerivative& d, double h) {
  QuadState out;
  out.position = s.position + h * d.position_dot;
  out.velocity = s.velocity + h * d.velocity_dot;
  out.rotation = s.rotation + h * d.rotation_dot;
  out.angular_velocity = s.angular_velocity + h * d.angular_velocity_dot;
  return out;
}

}  // namespace

void VehicleParams::validate() const {
  SP_CHECK(std::isfinite(mass_kg) && mass_kg > 0.0, "mass_kg must be > 0, got {}", mass_kg);
  SP_CHECK(inertia_kgm2.allFinite() && (inertia_kgm2.array() > 0.0).all(),
           "inertia_kgm2 must be positive, got ({}, {}, {})", inertia_kgm2.x(), inertia_kgm2.y(),
           inertia_kgm2.z());
  SP_CHECK(std::isfinite(gravity_mps2) && gravity_mps2 >= 0.0, "gravity_mps2 must be >= 0, got {}",
           gravity_mps2);
  SP_CHECK(std::isfinite(min_thrust_n) && std::isfinite(max_thrust_n) && min_thrust_n >= 0.0 &&
               max_thrust_n > min_thrust_n,
           "thrust range must satisfy 0 <= min < max, got [{}, {}] N", min_thrust_n, max_thrust_n);
  SP_CHECK(max_moment_nm.allFinite() && (max_moment_nm.array() > 0.0).all(),
           "max_moment_nm must be positive, got ({}, {}, {})", max_moment_nm.x(), max_moment_nm.y(),
           max_moment_nm.z());
}

QuadrotorDynamics::QuadrotorDynamics(const VehicleParams& params) : params_(params) {
  params_.validate();
}

QuadStateDerivative QuadrotorDynamics::derivative(const QuadState& s, const QuadInput& u) const {
  const double m = params_.mass_kg;
  const Vec3& j = params_.inertia_kgm2;
  QuadStateDerivative d;
  d.position_dot = s.velocity;  // (1) x' = v
  // (2') m v' = f R e3 - m g e3. The force is summed before dividing by m so that hover with
  // f = m g gives exactly zero acceleration.
  Vec3 force = u.thrust_n * s.rotation.col(2);
  force.z() -= m * params_.gravity_mps2;
  d.velocity_dot = force / m;
  d.rotation_dot = s.rotation * hat(s.angular_velocity);  // (3) R' = R Omega^
  // (4) J Omega' = M - Omega x J Omega, J diagonal.
  const Vec3 j_omega = j.cwiseProduct(s.angular_velocity);
  d.angular_velocity_dot = (u.moment_nm - s.angular_velocity.cross(j_omega)).cwiseQuotient(j);
  return d;
}

QuadInput saturate(const VehicleParams& params, const QuadInput& u) {
  QuadInput out;
  out.thrust_n = std::clamp(u.thrust_n, params.min_thrust_n, params.max_thrust_n);
  out.moment_nm = u.moment_nm.cwiseMax(-params.max_moment_nm).cwiseMin(params.max_moment_nm);
  return out;
}

QuadState QuadrotorDynamics::step(const QuadState& s, const QuadInput& u, double dt_s) const {
  SP_CHECK(std::isfinite(dt_s) && dt_s > 0.0, "step dt_s must be > 0, got {}", dt_s);
  SP_CHECK(std::isfinite(u.thrust_n) && u.moment_nm.allFinite(),
           "non-finite input: thrust {} N, moment ({}, {}, {}) N m", u.thrust_n, u.moment_nm.x(),
           u.moment_nm.y(), u.moment_nm.z());
  const QuadInput us = saturate(u);
  const QuadStateDerivative k1 = derivative(s, us);
  const QuadStateDerivative k2 = derivative(addScaled(s, k1, 0.5 * dt_s), us);
  const QuadStateDerivative k3 = derivative(addScaled(s, k2, 0.5 * dt_s), us);
  const QuadStateDerivative k4 = derivative(addScaled(s, k3, dt_s), us);
  const double w = dt_s / 6.0;
  QuadState out;
  out.position = s.position + w * (k1.position_dot + 2.0 * k2.position_dot + 2.0 * k3.position_dot +
                                   k4.position_dot);
  out.velocity = s.velocity + w * (k1.velocity_dot + 2.0 * k2.velocity_dot + 2.0 * k3.velocity_dot +
                                   k4.velocity_dot);
  out.rotation = orthonormalize(s.rotation + w * (k1.rotation_dot + 2.0 * k2.rotation_dot +
                                                  2.0 * k3.rotation_dot + k4.rotation_dot));
  out.angular_velocity =
      s.angular_velocity + w * (k1.angular_velocity_dot + 2.0 * k2.angular_velocity_dot +
                                2.0 * k3.angular_velocity_dot + k4.angular_velocity_dot);
  return out;
}

double QuadrotorDynamics::rotationalEnergy(const QuadState& s) const {
  return 0.5 * s.angular_velocity.dot(params_.inertia_kgm2.cwiseProduct(s.angular_velocity));
}

Vec3 QuadrotorDynamics::angularMomentumWorld(const QuadState& s) const {
  return s.rotation * params_.inertia_kgm2.cwiseProduct(s.angular_velocity);
}

}  // namespace swarmplan::sim
