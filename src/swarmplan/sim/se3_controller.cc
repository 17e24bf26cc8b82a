#include "swarmplan/sim/se3_controller.h"

#include <cmath>

#include "swarmplan/common/check.h"
#include "swarmplan/sim/so3.h"

namespace swarmplan::sim {
namespace {

bool nonNegativeFinite(const Vec3& v) { return v.allFinite() && (v.array() >= 0.0).all(); }

}  // namespace

void Se3ControllerOptions::validate() const {
  SP_CHECK(
      nonNegativeFinite(position_gain_per_s2) && nonNegativeFinite(velocity_gain_per_s) &&
          nonNegativeFinite(attitude_gain_per_s2) && nonNegativeFinite(angular_rate_gain_per_s),
      "controller gains must be finite and >= 0 (position ({}, {}, {}), velocity ({}, {}, {}), "
      "attitude ({}, {}, {}), rate ({}, {}, {}))",
      position_gain_per_s2.x(), position_gain_per_s2.y(), position_gain_per_s2.z(),
      velocity_gain_per_s.x(), velocity_gain_per_s.y(), velocity_gain_per_s.z(),
      attitude_gain_per_s2.x(), attitude_gain_per_s2.y(), attitude_gain_per_s2.z(),
      angular_rate_gain_per_s.x(), angular_rate_gain_per_s.y(), angular_rate_gain_per_s.z());
}

Se3Controller::Se3Controller(const VehicleParams& params, const Se3ControllerOptions& options)
    : params_(params), options_(options) {
  params_.validate();
  options_.validate();
}

Se3ControllerOutput Se3Controller::compute(const QuadState& state, const FlatReference& ref) const {
  SP_CHECK(ref.position.allFinite() && ref.velocity.allFinite() && ref.acceleration.allFinite() &&
               ref.jerk.allFinite() && std::isfinite(ref.yaw) && std::isfinite(ref.yaw_rate),
           "non-finite reference: position ({}, {}, {})", ref.position.x(), ref.position.y(),
           ref.position.z());
  const double m = params_.mass_kg;
  const Vec3& j = params_.inertia_kgm2;
  const Mat3& r = state.rotation;
  const Vec3& omega = state.angular_velocity;
  constexpr double kTiny = 1e-9;

  Se3ControllerOutput out;
  // Translational loop.
  out.position_error = state.position - ref.position;
  out.velocity_error = state.velocity - ref.velocity;
  Vec3 accel_cmd = -options_.position_gain_per_s2.cwiseProduct(out.position_error) -
                   options_.velocity_gain_per_s.cwiseProduct(out.velocity_error) + ref.acceleration;
  accel_cmd.z() += params_.gravity_mps2;
  out.desired_force_n = m * accel_cmd;
  const double force_norm = out.desired_force_n.norm();
  const double thrust = out.desired_force_n.dot(r.col(2));

  // Desired attitude R_d = [b1_d b2_d b3_d].
  const Vec3 b3 = force_norm > kTiny ? Vec3(out.desired_force_n / force_norm) : Vec3(r.col(2));
  const Vec3 b1c(std::cos(ref.yaw), std::sin(ref.yaw), 0.0);
  Vec3 n = b3.cross(b1c);
  double n_norm = n.norm();
  if (n_norm < kTiny) {  // thrust axis horizontal along the yaw heading: keep the current b1
    n = b3.cross(r.col(0));
    n_norm = n.norm();
    if (n_norm < kTiny) {
      n = b3.cross(r.col(1));
      n_norm = n.norm();
    }
  }
  const Vec3 b2 = n / n_norm;
  const Vec3 b1 = b2.cross(b3);
  out.desired_rotation.col(0) = b1;
  out.desired_rotation.col(1) = b2;
  out.desired_rotation.col(2) = b3;
  const Mat3& rd = out.desired_rotation;

  // Desired angular velocity from the flat outputs (jerk, yaw rate).
  if (options_.feedforward_angular_velocity && force_norm > kTiny) {
    const Vec3 h = (m / force_norm) * (ref.jerk - b3.dot(ref.jerk) * b3);  // h_Omega = b3_d'
    const double wx = -h.dot(b2);
    const double wy = h.dot(b1);
    const Vec3 b1c_perp(-b1c.y(), b1c.x(), 0.0);  // e3 x b1c
    const double wz = (ref.yaw_rate * b1c_perp.dot(b2) + wx * b1c.dot(b3)) / n_norm;
    out.desired_angular_velocity = Vec3(wx, wy, wz);
  }

  // Attitude loop.
  const Mat3 rt_rd = r.transpose() * rd;
  // vee() keeps the skew part, so vee(R_d^T R) = 1/2 (R_d^T R - R^T R_d)^v = e_R.
  out.attitude_error = vee(rt_rd.transpose());
  const Vec3 omega_d_body = rt_rd * out.desired_angular_velocity;
  out.angular_velocity_error = omega - omega_d_body;
  Vec3 moment =
      -j.cwiseProduct(options_.attitude_gain_per_s2.cwiseProduct(out.attitude_error)) -
      j.cwiseProduct(options_.angular_rate_gain_per_s.cwiseProduct(out.angular_velocity_error));
  if (options_.feedforward_gyroscopic) {
    moment += omega.cross(j.cwiseProduct(omega)) - j.cwiseProduct(omega.cross(omega_d_body));
  }

  out.unsaturated_input.thrust_n = thrust;
  out.unsaturated_input.moment_nm = moment;
  out.input = saturate(params_, out.unsaturated_input);
  out.saturated = out.input.thrust_n != thrust || out.input.moment_nm != moment;
  return out;
}

}  // namespace swarmplan::sim
