// Software in the loop for one drone process: the simulated vehicle (SE(3) controller + RK4
// quadrotor) advanced in whole control periods up to a given time, tracking the committed
// trajectory, with the tracking figures the simulator reports. Clock-free: the real-time loop
// passes the wall time; the vehicle's own time is start + k / rate, so it tracks the wall clock
// to within one period while the loop keeps up (a late loop catches up, bounded per call).
#pragma once

#include <cstdint>

#include "swarmplan/sim/vehicle_simulator.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::runtime {

class TrackedVehicle {
 public:
  TrackedVehicle(const sim::VehicleParams& params, const sim::Se3ControllerOptions& controller,
                 const Vec3& start, TimeS t0_s, double control_rate_hz);

  /// Steps while a whole period ends by now_s, at most max_steps; returns the steps taken.
  /// `reference` is sampled at each period's start (the committed trajectory of the agent).
  int advanceTo(TimeS now_s, const traj::UniformBspline& reference, int max_steps = 1000);

  [[nodiscard]] const sim::VehicleSimulator& vehicle() const { return vehicle_; }
  [[nodiscard]] TimeS time() const { return vehicle_.time(); }
  [[nodiscard]] const Vec3& position() const { return vehicle_.state().position; }
  [[nodiscard]] const Vec3& velocity() const { return vehicle_.state().velocity; }
  /// ∫||j_ref||² dt over the steps taken.
  [[nodiscard]] double jerkIntegral() const { return jerk_integral_; }
  /// max ||x - x_ref|| over the steps taken.
  [[nodiscard]] double maxTrackingError() const { return max_tracking_error_; }
  /// Largest now_s - time() left after a call (how far the loop fell behind the clock).
  [[nodiscard]] double maxLagS() const { return max_lag_s_; }

 private:
  sim::VehicleSimulator vehicle_;
  double jerk_integral_ = 0.0;
  double max_tracking_error_ = 0.0;
  double max_lag_s_ = 0.0;
};

}  // namespace swarmplan::runtime
