// Geometric tracking controller on SE(3) (Lee, Leok & McClamroch, CDC 2010), fed by the flat
// outputs of the reference (position and its derivatives up to jerk, yaw and yaw rate).
//
// Written for the z-up model of quadrotor_dynamics.h (m v' = -m g e3 + f R e3). With per-axis
// gains normalized by mass and inertia (k_x = m * position_gain, k_R = J * attitude_gain, ...):
//   e_x = x - x_d,  e_v = v - v_d
//   F_d = m (-k_x e_x - k_v e_v + g e3 + a_d)          desired force, world frame
//   f   = F_d . R e3                                    collective thrust
//   b3_d = F_d / |F_d|,  b1c = (cos psi, sin psi, 0)
//   b2_d = b3_d x b1c / |b3_d x b1c|,  b1_d = b2_d x b3_d,  R_d = [b1_d b2_d b3_d]
//   e_R = 1/2 (R_d^T R - R^T R_d)^v,  e_Omega = Omega - R^T R_d Omega_d
//   M   = -k_R e_R - k_Omega e_Omega + Omega x J Omega - J (Omega^ R^T R_d Omega_d)
// (the J R^T R_d Omega_d' term of Lee et al. is dropped: it needs snap, which a cubic B-spline
// reference does not have.)
//
// Desired angular velocity from differential flatness, using F_d' ~ m j_d (feed-forward):
//   h_Omega = b3_d' = (m / |F_d|) (j_d - (b3_d . j_d) b3_d)
//   Omega_d,x = -h_Omega . b2_d,  Omega_d,y = h_Omega . b1_d
//   Omega_d,z = (psi' (e3 x b1c) . b2_d + Omega_d,x (b1c . b3_d)) / |b3_d x b1c|
// The last line is exact for the b1c-projection construction of R_d above (it reduces to psi'
// at hover); it follows from Omega_d,z = b1_d' . b2_d.
#pragma once

#include "swarmplan/common/types.h"
#include "swarmplan/sim/quadrotor_dynamics.h"

namespace swarmplan::sim {

/// Flat outputs of a reference trajectory at one instant (world frame, z up).
struct FlatReference {
  Vec3 position = Vec3::Zero();      // x_d, m
  Vec3 velocity = Vec3::Zero();      // v_d, m/s
  Vec3 acceleration = Vec3::Zero();  // a_d, m/s^2
  Vec3 jerk = Vec3::Zero();          // j_d, m/s^3
  double yaw = 0.0;                  // psi, rad (heading of b1 projected on the horizontal plane)
  double yaw_rate = 0.0;             // psi', rad/s
};

/// Gains, normalized by mass (position loop) and by the principal inertias (attitude loop), so
/// that one set works across vehicles. Defaults: position loop critically damped at 4 rad/s,
/// roll/pitch at 20 rad/s and yaw at 10 rad/s, good for 500-1000 Hz control.
struct Se3ControllerOptions {
  Vec3 position_gain_per_s2 = Vec3(16.0, 16.0, 16.0);     // k_x / m
  Vec3 velocity_gain_per_s = Vec3(8.0, 8.0, 8.0);         // k_v / m
  Vec3 attitude_gain_per_s2 = Vec3(400.0, 400.0, 100.0);  // k_R / J (per body axis)
  Vec3 angular_rate_gain_per_s = Vec3(40.0, 40.0, 20.0);  // k_Omega / J (per body axis)
  /// Use Omega_d from the reference jerk and yaw rate (else Omega_d = 0).
  bool feedforward_angular_velocity = true;
  /// Add the gyroscopic terms Omega x J Omega - J Omega^ R^T R_d Omega_d to M.
  bool feedforward_gyroscopic = true;

  /// Throws UsageError for negative or non-finite gains.
  void validate() const;
};

/// Controller result with the intermediate quantities (for logging and tests).
struct Se3ControllerOutput {
  QuadInput input;                               // f and M after actuator saturation
  QuadInput unsaturated_input;                   // f and M before saturation
  Vec3 desired_force_n = Vec3::Zero();           // F_d, world
  Mat3 desired_rotation = Mat3::Identity();      // R_d
  Vec3 desired_angular_velocity = Vec3::Zero();  // Omega_d, in the desired body frame
  Vec3 position_error = Vec3::Zero();            // e_x
  Vec3 velocity_error = Vec3::Zero();            // e_v
  Vec3 attitude_error = Vec3::Zero();            // e_R
  Vec3 angular_velocity_error = Vec3::Zero();    // e_Omega
  bool saturated = false;                        // true if any actuator limit clipped the command
};

class Se3Controller {
 public:
  explicit Se3Controller(const VehicleParams& params = {},
                         const Se3ControllerOptions& options = {});

  [[nodiscard]] const VehicleParams& params() const { return params_; }
  [[nodiscard]] const Se3ControllerOptions& options() const { return options_; }

  /// Thrust and moment for `state` to track `ref`. Stateless; throws UsageError for a
  /// non-finite reference.
  [[nodiscard]] Se3ControllerOutput compute(const QuadState& state, const FlatReference& ref) const;

 private:
  VehicleParams params_;
  Se3ControllerOptions options_;
};

}  // namespace swarmplan::sim
