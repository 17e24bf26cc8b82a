#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "swarmplan/common/check.h"
#include "swarmplan/sim/quadrotor_dynamics.h"
#include "swarmplan/sim/se3_controller.h"
#include "swarmplan/sim/so3.h"
#include "swarmplan/sim/vehicle_simulator.h"

namespace swarmplan::sim {
namespace {

Mat3 rotX(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }

double rotationAngle(const Mat3& r) {
  return std::acos(std::clamp((r.trace() - 1.0) / 2.0, -1.0, 1.0));
}

QuadState integrate(const QuadrotorDynamics& dyn, QuadState s, const QuadInput& u, double dt,
                    int steps) {
  for (int i = 0; i < steps; ++i) s = dyn.step(s, u, dt);
  return s;
}

TEST(So3, HatVeeRoundTripAndCross) {
  const Vec3 x(0.3, -1.2, 2.0), y(-0.7, 0.4, 1.1);
  EXPECT_NEAR((hat(x) * y - x.cross(y)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((vee(hat(x)) - x).norm(), 0.0, 1e-15);
}

TEST(So3, OrthonormalizeProjectsPerturbedAndFarMatrices) {
  const Mat3 r = Eigen::AngleAxisd(0.9, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  Mat3 near = r;
  near(0, 1) += 1e-4;
  near(2, 2) -= 2e-4;
  const Mat3 p = orthonormalize(near);
  EXPECT_LT(orthonormalityError(p), 1e-14);
  EXPECT_NEAR(p.determinant(), 1.0, 1e-14);
  EXPECT_LT((p - r).norm(), 3e-4);
  const Mat3 far = 3.0 * r + 0.5 * Mat3::Ones();  // through the SVD branch
  const Mat3 q = orthonormalize(far);
  EXPECT_LT(orthonormalityError(q), 1e-14);
  EXPECT_NEAR(q.determinant(), 1.0, 1e-14);
  Mat3 bad = r;
  bad(1, 1) = std::nan("");
  EXPECT_THROW((void)orthonormalize(bad), UsageError);
}

TEST(QuadrotorDynamics, DerivativeMatchesHandComputation) {
  const VehicleParams p;
  const QuadrotorDynamics dyn(p);
  QuadState s;
  s.velocity = Vec3(0.5, 0.0, -1.0);
  s.rotation = rotX(std::numbers::pi / 6.0);  // b3 = (0, -sin 30, cos 30)
  s.angular_velocity = Vec3(1.0, 2.0, 0.0);
  const double g = p.gravity_mps2;
  const QuadInput u{2.0 * p.mass_kg * g, Vec3(0.01, 0.0, 0.0)};
  const QuadStateDerivative d = dyn.derivative(s, u);
  EXPECT_NEAR((d.position_dot - s.velocity).norm(), 0.0, 1e-15);
  EXPECT_NEAR((d.velocity_dot - Vec3(0.0, -2.0 * g * 0.5, 2.0 * g * std::sqrt(0.75) - g)).norm(),
              0.0, 1e-12);
  Mat3 omega_hat;
  omega_hat << 0, 0, 2, 0, 0, -1, -2, 1, 0;
  EXPECT_NEAR((d.rotation_dot - s.rotation * omega_hat).norm(), 0.0, 1e-15);
  // J Omega = (0.0025, 0.0042, 0); Omega x J Omega = (0, 0, 0.0042 - 0.005) = (0, 0, -0.0008).
  EXPECT_NEAR(d.angular_velocity_dot.x(), 0.01 / 0.0025, 1e-12);
  EXPECT_NEAR(d.angular_velocity_dot.y(), 0.0, 1e-12);
  EXPECT_NEAR(d.angular_velocity_dot.z(), 0.0008 / 0.0043, 1e-12);
}

TEST(QuadrotorDynamics, HoverEquilibriumStaysFixed) {
  const VehicleParams p;
  const QuadrotorDynamics dyn(p);
  QuadState s0;
  s0.position = Vec3(1.0, -2.0, 1.5);
  const QuadInput hover{p.mass_kg * p.gravity_mps2, Vec3::Zero()};
  const QuadState s = integrate(dyn, s0, hover, 1e-3, 5000);  // 5 s at 1 kHz
  EXPECT_LT((s.position - s0.position).norm(), 1e-9);
  EXPECT_LT(s.velocity.norm(), 1e-9);
  EXPECT_LT((s.rotation - Mat3::Identity()).norm(), 1e-9);
  EXPECT_LT(s.angular_velocity.norm(), 1e-9);
}

TEST(QuadrotorDynamics, FreeFallIsExactParabola) {
  const VehicleParams p;
  const QuadrotorDynamics dyn(p);
  QuadState s;
  s.position = Vec3(0.0, 0.0, 2.0);
  const double dt = 2e-3;
  for (int i = 1; i <= 1000; ++i) {  // 2 s at 500 Hz
    s = dyn.step(s, QuadInput{}, dt);
    if (i % 100 == 0) {
      const double t = i * dt;
      EXPECT_NEAR(s.position.z(), 2.0 - 0.5 * p.gravity_mps2 * t * t, 1e-9) << "t=" << t;
      EXPECT_NEAR(s.velocity.z(), -p.gravity_mps2 * t, 1e-9) << "t=" << t;
      EXPECT_EQ(s.position.x(), 0.0);
      EXPECT_EQ(s.velocity.y(), 0.0);
    }
  }
}

TEST(QuadrotorDynamics, TorqueFreeSpinAboutPrincipalAxis) {
  const QuadrotorDynamics dyn;
  for (int axis = 0; axis < 3; ++axis) {
    QuadState s;
    s.angular_velocity = Vec3::Zero();
    s.angular_velocity(axis) = 3.0;
    const Vec3 omega0 = s.angular_velocity;
    const double dt = 1e-3;
    const int steps = 10000;
    s = integrate(dyn, s, QuadInput{}, dt, steps);
    EXPECT_LT((s.angular_velocity - omega0).norm(), 1e-12) << "axis " << axis;
    EXPECT_LT(orthonormalityError(s.rotation), 1e-9);
    EXPECT_NEAR(s.rotation.determinant(), 1.0, 1e-9);
    // Closed form: R(t) = exp(t Omega^), a rotation by 3 t about the axis.
    const Mat3 exact = Eigen::AngleAxisd(3.0 * dt * steps, Vec3::Unit(axis)).toRotationMatrix();
    EXPECT_LT((s.rotation - exact).norm(), 1e-8) << "axis " << axis;
  }
}

TEST(QuadrotorDynamics, TorqueFreeTumbleConservesEnergyAndMomentum) {
  const QuadrotorDynamics dyn;
  QuadState s;
  s.rotation = Eigen::AngleAxisd(0.4, Vec3(1, -1, 2).normalized()).toRotationMatrix();
  s.angular_velocity = Vec3(2.0, 1.5, -3.0);  // not about a principal axis: it tumbles
  const double e0 = dyn.rotationalEnergy(s);
  const Vec3 l0 = dyn.angularMomentumWorld(s);
  const Vec3 omega0 = s.angular_velocity;
  double max_e_err = 0.0, max_l_err = 0.0, max_omega_change = 0.0;
  for (int i = 0; i < 5000; ++i) {  // 5 s at 1 kHz
    s = dyn.step(s, QuadInput{}, 1e-3);
    max_e_err = std::max(max_e_err, std::abs(dyn.rotationalEnergy(s) - e0) / e0);
    max_l_err = std::max(max_l_err, (dyn.angularMomentumWorld(s) - l0).norm() / l0.norm());
    max_omega_change = std::max(max_omega_change, (s.angular_velocity - omega0).norm());
  }
  EXPECT_GT(max_omega_change, 0.5);  // Omega really moves in the body frame
  EXPECT_LT(max_e_err, 1e-9);
  EXPECT_LT(max_l_err, 1e-9);
  EXPECT_LT(orthonormalityError(s.rotation), 1e-12);
}

TEST(QuadrotorDynamics, Rk4ConvergesAtFourthOrder) {
  const VehicleParams p;
  const QuadrotorDynamics dyn(p);
  QuadState s0;
  s0.rotation = Eigen::AngleAxisd(0.3, Vec3(1, 2, 0).normalized()).toRotationMatrix();
  s0.velocity = Vec3(0.5, -0.2, 0.1);
  s0.angular_velocity = Vec3(1.0, -0.8, 0.6);
  const QuadInput u{1.1 * p.mass_kg * p.gravity_mps2, Vec3(0.002, -0.001, 0.0005)};
  const double t_end = 1.0;
  auto run = [&](int steps) { return integrate(dyn, s0, u, t_end / steps, steps); };
  auto error = [](const QuadState& a, const QuadState& b) {
    return (a.position - b.position).norm() + (a.velocity - b.velocity).norm() +
           (a.rotation - b.rotation).norm() + (a.angular_velocity - b.angular_velocity).norm();
  };
  const QuadState ref = run(6400);
  const double e1 = error(run(50), ref);
  const double e2 = error(run(100), ref);
  const double e3 = error(run(200), ref);
  EXPECT_GT(e1, 1e-10);  // the test is meaningful: not at round-off
  EXPECT_NEAR(e1 / e2, 16.0, 3.0) << e1 << " " << e2;
  EXPECT_NEAR(e2 / e3, 16.0, 3.0) << e2 << " " << e3;
}

TEST(QuadrotorDynamics, StepSaturatesInputs) {
  const VehicleParams p;
  const QuadrotorDynamics dyn(p);
  const QuadInput big{1e3, Vec3(5.0, -5.0, 5.0)};
  const QuadInput sat = dyn.saturate(big);
  EXPECT_EQ(sat.thrust_n, p.max_thrust_n);
  EXPECT_EQ(sat.moment_nm, Vec3(1.0, -1.0, 0.3));
  EXPECT_EQ(dyn.saturate(QuadInput{-3.0, Vec3::Zero()}).thrust_n, p.min_thrust_n);
  const QuadState a = dyn.step(QuadState{}, big, 1e-3);
  const QuadState b = dyn.step(QuadState{}, sat, 1e-3);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.angular_velocity, b.angular_velocity);
}

TEST(QuadrotorDynamics, RejectsMisuse) {
  const QuadrotorDynamics dyn;
  EXPECT_THROW((void)dyn.step(QuadState{}, QuadInput{}, 0.0), UsageError);
  EXPECT_THROW((void)dyn.step(QuadState{}, QuadInput{std::nan(""), Vec3::Zero()}, 1e-3),
               UsageError);
  VehicleParams bad;
  bad.mass_kg = -1.0;
  EXPECT_THROW(QuadrotorDynamics{bad}, UsageError);
  bad = VehicleParams{};
  bad.max_thrust_n = 0.0;
  EXPECT_THROW(QuadrotorDynamics{bad}, UsageError);
  bad = VehicleParams{};
  bad.inertia_kgm2.y() = 0.0;
  EXPECT_THROW(QuadrotorDynamics{bad}, UsageError);
}

// ---------------------------------------------------------------------------------- controller

FlatReference circleReference(double t, double radius, double speed, double z) {
  const double w = speed / radius;
  const double c = std::cos(w * t), s = std::sin(w * t);
  FlatReference ref;
  ref.position = Vec3(radius * c, radius * s, z);
  ref.velocity = Vec3(-radius * w * s, radius * w * c, 0.0);
  ref.acceleration = Vec3(-radius * w * w * c, -radius * w * w * s, 0.0);
  ref.jerk = Vec3(radius * w * w * w * s, -radius * w * w * w * c, 0.0);
  return ref;
}

/// A 3-D Lissajous-like curve with changing yaw, for the flatness checks.
FlatReference wobbleReference(double t) {
  FlatReference ref;
  ref.position = Vec3(std::sin(1.3 * t), 0.8 * std::cos(0.9 * t), 1.0 + 0.3 * std::sin(2.0 * t));
  ref.velocity = Vec3(1.3 * std::cos(1.3 * t), -0.72 * std::sin(0.9 * t), 0.6 * std::cos(2.0 * t));
  ref.acceleration =
      Vec3(-1.69 * std::sin(1.3 * t), -0.648 * std::cos(0.9 * t), -1.2 * std::sin(2.0 * t));
  ref.jerk = Vec3(-2.197 * std::cos(1.3 * t), 0.5832 * std::sin(0.9 * t), -2.4 * std::cos(2.0 * t));
  ref.yaw = 0.7 * std::sin(t) + 0.4;
  ref.yaw_rate = 0.7 * std::cos(t);
  return ref;
}

QuadState onReference(const FlatReference& ref) {
  QuadState s;
  s.position = ref.position;
  s.velocity = ref.velocity;
  return s;
}

TEST(Se3Controller, DesiredAngularVelocityMatchesDerivativeOfDesiredRotation) {
  const Se3Controller ctrl;
  const double h = 1e-5;
  for (double t : {0.0, 0.7, 1.9, 3.3}) {
    const Se3ControllerOutput mid =
        ctrl.compute(onReference(wobbleReference(t)), wobbleReference(t));
    const Mat3 rp =
        ctrl.compute(onReference(wobbleReference(t + h)), wobbleReference(t + h)).desired_rotation;
    const Mat3 rm =
        ctrl.compute(onReference(wobbleReference(t - h)), wobbleReference(t - h)).desired_rotation;
    // R_d' = R_d Omega_d^  =>  Omega_d = (R_d^T R_d')^v.
    const Vec3 omega_fd = vee(mid.desired_rotation.transpose() * (rp - rm) / (2.0 * h));
    EXPECT_LT((mid.desired_angular_velocity - omega_fd).norm(), 1e-6)
        << "t=" << t << " analytic " << mid.desired_angular_velocity.transpose() << " fd "
        << omega_fd.transpose();
    EXPECT_GT(mid.desired_angular_velocity.norm(), 0.1);
  }
}

TEST(Se3Controller, ZeroErrorOnReferenceGivesFeedForwardOnly) {
  const VehicleParams p;
  const Se3Controller ctrl(p);
  const FlatReference ref = wobbleReference(1.1);
  QuadState s = onReference(ref);
  const Se3ControllerOutput first = ctrl.compute(s, ref);
  s.rotation = first.desired_rotation;
  s.angular_velocity = first.desired_angular_velocity;
  const Se3ControllerOutput out = ctrl.compute(s, ref);
  EXPECT_LT(out.attitude_error.norm(), 1e-14);
  EXPECT_LT(out.angular_velocity_error.norm(), 1e-14);
  Vec3 expected_force = p.mass_kg * ref.acceleration;
  expected_force.z() += p.mass_kg * p.gravity_mps2;
  EXPECT_NEAR(out.input.thrust_n, expected_force.norm(), 1e-12);
  // Lee et al.'s yaw convention: b1c = (cos psi, sin psi, 0) lies in the b1_d-b3_d plane, on the
  // b1_d side.
  const Vec3 b1c(std::cos(ref.yaw), std::sin(ref.yaw), 0.0);
  EXPECT_NEAR(out.desired_rotation.col(1).dot(b1c), 0.0, 1e-14);
  EXPECT_GT(out.desired_rotation.col(0).dot(b1c), 0.9);
  EXPECT_LT(orthonormalityError(out.desired_rotation), 1e-14);
}

TEST(Se3Controller, OutputIsSaturated) {
  const VehicleParams p;
  const Se3Controller ctrl(p);
  FlatReference ref;
  ref.position = Vec3(0, 0, 100.0);  // absurd step: thrust and moments clip
  QuadState s;
  s.rotation = rotX(1.0);
  const Se3ControllerOutput out = ctrl.compute(s, ref);
  EXPECT_TRUE(out.saturated);
  EXPECT_LE(out.input.thrust_n, p.max_thrust_n);
  EXPECT_GT(out.unsaturated_input.thrust_n, p.max_thrust_n);
  EXPECT_LE(out.input.moment_nm.cwiseAbs().maxCoeff(), p.max_moment_nm.maxCoeff());
  Se3ControllerOptions bad;
  bad.velocity_gain_per_s.x() = -1.0;
  EXPECT_THROW(Se3Controller(p, bad), UsageError);
}

TEST(Se3Controller, ConvergesToHoverPointFromHalfMetreOffset) {
  const Vec3 goal(1.0, 2.0, 1.0);
  FlatReference ref;
  ref.position = goal;
  ref.yaw = 0.5;
  QuadState s;
  s.position = goal + 0.5 * Vec3(1.0, -1.0, 0.5).normalized();  // 0.5 m off, at rest, level
  VehicleSimulator sim(VehicleParams{}, Se3ControllerOptions{}, s, 0.0);
  sim.runUntil(3.0, [&](TimeS) { return ref; });
  EXPECT_NEAR(sim.time(), 3.0, 1e-12);
  EXPECT_LT((sim.state().position - goal).norm(), 0.01);
  // Then it stays there, level with the requested yaw.
  sim.runUntil(5.0, [&](TimeS) { return ref; });
  EXPECT_LT((sim.state().position - goal).norm(), 1e-4);
  EXPECT_LT(sim.state().velocity.norm(), 1e-3);
  const Mat3 expected = Eigen::AngleAxisd(0.5, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_LT(rotationAngle(expected.transpose() * sim.state().rotation), 1e-3);
}

struct CircleTrackingResult {
  double max_position_error_m = 0.0;
  double max_attitude_error = 0.0;  // |e_R|
  double max_tilt_rad = 0.0;
  double final_orthonormality_error = 0.0;
};

/// Starts at rest on a circle whose reference already moves at `speed`; measures the errors over
/// one full lap after a 2 s transient.
CircleTrackingResult trackCircle(const Se3ControllerOptions& options, double rate_hz) {
  const double radius = 2.0, speed = 1.5, z = 1.0;
  auto ref_fn = [&](TimeS t) { return circleReference(t, radius, speed, z); };
  QuadState s;
  s.position = ref_fn(0.0).position;
  VehicleSimulator sim(VehicleParams{}, options, s, 0.0,
                       VehicleSimulatorOptions{.control_rate_hz = rate_hz});
  sim.runUntil(2.0, ref_fn);
  CircleTrackingResult r;
  const double t_end = 2.0 + 2.0 * std::numbers::pi * radius / speed;
  while (sim.time() < t_end) {
    sim.step(ref_fn(sim.time()));
    r.max_position_error_m = std::max(r.max_position_error_m,
                                      (sim.state().position - ref_fn(sim.time()).position).norm());
    r.max_attitude_error = std::max(r.max_attitude_error, sim.lastControl().attitude_error.norm());
    r.max_tilt_rad =
        std::max(r.max_tilt_rad, std::acos(std::clamp(sim.state().rotation(2, 2), -1.0, 1.0)));
  }
  r.final_orthonormality_error = orthonormalityError(sim.state().rotation);
  return r;
}

TEST(Se3Controller, TracksCircleAt500Hz) {
  const CircleTrackingResult r = trackCircle(Se3ControllerOptions{}, 500.0);
  std::printf("circle 500 Hz: max position error %.6f m, max |e_R| %.6f, max tilt %.4f rad\n",
              r.max_position_error_m, r.max_attitude_error, r.max_tilt_rad);
  EXPECT_LT(r.max_position_error_m, 0.005);  // achieved: ~1.9 mm
  EXPECT_LT(r.max_attitude_error, 0.002);    // achieved: ~0.7 mrad
  // Centripetal 1.125 m/s^2 needs atan(1.125 / 9.81) = 0.114 rad of tilt; stay close to that.
  EXPECT_LT(r.max_tilt_rad, 0.13);
  EXPECT_LT(r.final_orthonormality_error, 1e-12);
}

TEST(Se3Controller, FeedForwardAngularVelocityImprovesCircleTracking) {
  Se3ControllerOptions no_ff;
  no_ff.feedforward_angular_velocity = false;
  const CircleTrackingResult with = trackCircle(Se3ControllerOptions{}, 1000.0);
  const CircleTrackingResult without = trackCircle(no_ff, 1000.0);
  std::printf("circle 1 kHz: max position error %.6f m with Omega_d, %.6f m without\n",
              with.max_position_error_m, without.max_position_error_m);
  EXPECT_LT(with.max_position_error_m, 0.005);
  EXPECT_LT(2.0 * with.max_position_error_m, without.max_position_error_m);
}

TEST(VehicleSimulator, CountsWholePeriods) {
  VehicleSimulator sim(
      VehicleParams{}, Se3ControllerOptions{}, QuadState{}, 10.0,
      VehicleSimulatorOptions{.control_rate_hz = 1000.0, .integration_substeps = 2});
  EXPECT_EQ(sim.runUntil(10.5, [](TimeS) { return FlatReference{}; }), 500);
  EXPECT_NEAR(sim.time(), 10.5, 1e-12);
  EXPECT_EQ(sim.runUntil(10.5004, [](TimeS) { return FlatReference{}; }), 0);
  EXPECT_THROW(VehicleSimulator(VehicleParams{}, Se3ControllerOptions{}, QuadState{}, 0.0,
                                VehicleSimulatorOptions{.control_rate_hz = 0.0}),
               UsageError);
}

}  // namespace
}  // namespace swarmplan::sim
