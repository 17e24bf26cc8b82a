// PX4's conventions against swarmplan's, clock-free (docs/px4.md): PX4 flies in a local NED frame
// (x north, y east, z down) whose origin is where its estimator started, i.e. where the vehicle
// stood on the ground; swarmplan's world is ENU (x east, y north, z up). Each vehicle's local
// frame is placed in the world at its scenario start, on the ground (Px4LocalFrame).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "swarmplan/common/types.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::runtime {

/// A direction (velocity, acceleration) NED -> ENU and back (the same swap, its own inverse).
Vec3 nedToEnu(const Vec3& v);
Vec3 enuToNed(const Vec3& v);
/// Heading: ENU yaw (from east, counter-clockwise) <-> NED yaw (from north, clockwise), in
/// (-pi, pi].
double enuYawToNed(double yaw_enu);
double nedYawToEnu(double yaw_ned);

/// One vehicle's local NED frame in the ENU world: its origin at origin_enu.
struct Px4LocalFrame {
  Vec3 origin_enu = Vec3::Zero();
  /// The frame of a vehicle that starts on the ground (z = ground_z) under `start`, its first
  /// odometry position there being first_ned (PX4's origin need not be where it stands: the
  /// estimator's altitude origin may lie above the ground).
  static Px4LocalFrame under(const Vec3& start, double ground_z = 0.0,
                             const Vec3& first_ned = Vec3::Zero());
  [[nodiscard]] Vec3 toWorld(const Vec3& ned) const { return origin_enu + nedToEnu(ned); }
  [[nodiscard]] Vec3 toLocal(const Vec3& enu) const { return enuToNed(enu - origin_enu); }
};

/// A trajectory_setpoint's content, NED in the vehicle's local frame.
struct Px4Setpoint {
  Vec3 position_ned = Vec3::Zero();
  Vec3 velocity_ned = Vec3::Zero();
  Vec3 acceleration_ned = Vec3::Zero();
  double yaw_ned = 0.0;
};

/// The setpoint that tracks `reference` at t: its position, velocity and acceleration, and a yaw
/// along the horizontal velocity while that exceeds yaw_speed_mps, else *yaw_enu held (updated).
Px4Setpoint sampleSetpoint(const traj::UniformBspline& reference, TimeS t,
                           const Px4LocalFrame& frame, double* yaw_enu, double yaw_speed_mps = 0.5);

/// A hold at `position` (ENU world): zero velocity and acceleration, yaw_enu.
Px4Setpoint holdSetpoint(const Vec3& position, const Px4LocalFrame& frame, double yaw_enu);

/// The lag of the flown path behind the commanded one: the shift tau (0..max_lag_s, 10 ms steps)
/// that minimizes the mean ||x(t) - x_ref(t - tau)|| over the samples where the reference moves
/// faster than min_speed_mps. The end-to-end setpoint -> odometry delay (bridge, PX4's control,
/// the vehicle, the odometry back). Negative when too few moving samples.
class TrackingLag {
 public:
  void add(double t_s, const Vec3& x, std::shared_ptr<const traj::UniformBspline> ref);
  [[nodiscard]] double estimateS(double max_lag_s = 0.8, double min_speed_mps = 0.5) const;

 private:
  struct Sample {
    double t_s;
    Vec3 x;
    std::shared_ptr<const traj::UniformBspline> ref;
  };
  std::vector<Sample> samples_;
};

/// Tracking error samples ||x - x_ref|| and their summary.
class TrackingError {
 public:
  void add(double error_m) { samples_.push_back(error_m); }
  [[nodiscard]] double max() const;
  [[nodiscard]] double p99() const;
  [[nodiscard]] std::size_t count() const { return samples_.size(); }

 private:
  std::vector<double> samples_;
};

}  // namespace swarmplan::runtime
