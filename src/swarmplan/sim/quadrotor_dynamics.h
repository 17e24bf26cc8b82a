// Rigid-body quadrotor model, paper eq. (1)-(4), and its RK4 integrator.
//
// Frames. The paper (after Lee, Leok & McClamroch 2010) writes the model in a z-DOWN world frame:
//   (1) x' = v,  (2) m v' = m g e3 - f R e3,  (3) R' = R Omega^,  (4) J Omega' + Omega x J Omega =
//   M.
// swarmplan's world frame is z-UP (the map spans z in [0, 2] m) and the body b3 axis points along
// the thrust (up at hover). Conjugating by the 180-degree rotation about x, diag(1, -1, -1), flips
// e3 in both frames, so gravity and thrust change sign together and eq. (2) becomes
//   (2') m v' = -m g e3 + f R e3,
// while (1), (3) and (4) keep their form (R still maps body to world, Omega is in the body frame,
// f >= 0 is the collective thrust along +b3, M the body moment).
#pragma once

#include "swarmplan/common/types.h"

namespace swarmplan::sim {

/// Vehicle constants. Defaults: a ~1 kg quadrotor with thrust-to-weight ratio ~3.
struct VehicleParams {
  double mass_kg = 0.98;                             // m
  Vec3 inertia_kgm2 = Vec3(0.0025, 0.0021, 0.0043);  // diagonal of J (principal axes = body axes)
  double gravity_mps2 = 9.81;                        // g
  double min_thrust_n = 0.0;                         // rotors cannot pull down
  double max_thrust_n = 28.84;                       // ~3 m g
  Vec3 max_moment_nm = Vec3(1.0, 1.0, 0.3);          // |M_i| bound per body axis

  /// Throws UsageError unless every value is finite and physically meaningful.
  void validate() const;
};

/// Full rigid-body state. position/velocity in the world frame (z up), rotation R maps body to
/// world, angular_velocity Omega in the body frame.
struct QuadState {
  Vec3 position = Vec3::Zero();          // x, m
  Vec3 velocity = Vec3::Zero();          // v, m/s
  Mat3 rotation = Mat3::Identity();      // R in SO(3)
  Vec3 angular_velocity = Vec3::Zero();  // Omega, rad/s (body)
};

/// Actuator command, held constant over an integration step.
struct QuadInput {
  double thrust_n = 0.0;          // f, collective thrust along +b3
  Vec3 moment_nm = Vec3::Zero();  // M, body moment
};

/// Time derivative of a QuadState (same layout; rotation_dot is R' = R Omega^, not in SO(3)).
struct QuadStateDerivative {
  Vec3 position_dot = Vec3::Zero();
  Vec3 velocity_dot = Vec3::Zero();
  Mat3 rotation_dot = Mat3::Zero();
  Vec3 angular_velocity_dot = Vec3::Zero();
};

/// The input after actuator saturation: thrust into [min_thrust_n, max_thrust_n], each moment
/// axis into [-max_moment_nm, max_moment_nm].
[[nodiscard]] QuadInput saturate(const VehicleParams& params, const QuadInput& u);

class QuadrotorDynamics {
 public:
  explicit QuadrotorDynamics(const VehicleParams& params = {});

  [[nodiscard]] const VehicleParams& params() const { return params_; }

  /// Right-hand side of eq. (1), (2'), (3), (4) for the input as given (no saturation).
  [[nodiscard]] QuadStateDerivative derivative(const QuadState& s, const QuadInput& u) const;

  /// saturate(params(), u).
  [[nodiscard]] QuadInput saturate(const QuadInput& u) const { return sim::saturate(params_, u); }

  /// One classical RK4 step of length dt_s with the saturated input held constant (zero-order
  /// hold). The result's rotation is projected back onto SO(3). Throws UsageError for dt_s <= 0.
  [[nodiscard]] QuadState step(const QuadState& s, const QuadInput& u, double dt_s) const;

  /// Rotational kinetic energy 1/2 Omega^T J Omega, J.
  [[nodiscard]] double rotationalEnergy(const QuadState& s) const;
  /// Angular momentum in the world frame, R J Omega (constant when M = 0).
  [[nodiscard]] Vec3 angularMomentumWorld(const QuadState& s) const;

 private:
  VehicleParams params_;
};

}  // namespace swarmplan::sim
