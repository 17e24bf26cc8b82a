// One drone's own perception in the simulator: its depth camera renders the ground-truth
// obstacles from the drone's simulated pose, each frame is fused into the drone's FusedMap and the
// local ESDF and inflated grid are brought up to date, so the drone's planner plans on what it
// has seen (FusedMap::inflated() for the front end, FusedMap::esdf() for optimization + CHECK).
//
// Mount: at the body centre, stabilised in roll and pitch (a gimbal), looking along the body's
// actual yaw (heading of the body x axis projected on the horizontal plane). A level camera also
// takes DepthCamera's fast column-wise rendering path.
//
// Start: initialize() marks a free sphere around the start, then renders `initial_scan_frames`
// frames at yaws spread evenly over 360 degrees from the initial heading, as a drone turning on the
// spot before take-off, so the first plan is not made blind. Then one frame per camera period.
//
// Clock-free: wall time per frame (render, fuse, ESDF) is measured only through an injected clock.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "swarmplan/common/rng.h"
#include "swarmplan/map/box_clearance.h"
#include "swarmplan/map/obstacles.h"
#include "swarmplan/perception/depth_camera.h"
#include "swarmplan/perception/fused_map.h"
#include "swarmplan/sim/onboard_sensor.h"

namespace swarmplan::perception {

struct DronePerceptionOptions {
  DepthCameraOptions camera;
  FusedMapOptions fusion;
  int initial_scan_frames = 4;  ///< >= 1; 1 renders only the frame along the initial heading
  /// initialize() observes the voxels within this distance of the start as free first (the
  /// take-off spot is known: the drone climbed there, and its surroundings are the operator's to
  /// clear; the camera's vertical field of view leaves the space right above and below it
  /// unseen, and the first known_window_s of a trajectory must keep its clearance to unseen
  /// space). 0: none.
  double start_free_radius_m = 1.0;
  /// firstUnsafeTime(): a trajectory is unsafe where its clearance to the map's occupied voxel
  /// boxes (clearance()) is below this (the planner's CHECK clearance).
  double required_clearance_m = 0.22;
  /// From a point already closer than required_clearance_m, only that point's clearance (less
  /// 1 cm) is required, not below this floor unless the point is (optim::ClearanceRule without
  /// the escape, as the committed trajectory was checked with it).
  double floor_clearance_m = 0.22;
  /// ... and over the first known_window_s from now also to the unobserved voxels (knownClearance()):
  /// the planner's PlannerOptions::known_window_s. 0: not watched.
  double known_window_s = 0.0;
  /// The window's clearance and floor to the unobserved voxels: the planner's
  /// PlannerOptions::knownClearanceM() and knownFloorClearanceM() (no map error: they count whole).
  double known_clearance_m = 0.22;
  double known_floor_clearance_m = 0.22;
  double check_step_s = 0.05;  ///< firstUnsafeTime() samples the trajectory this often
  std::uint64_t noise_seed = 1;
};

/// Wall time of every frame (empty without a clock) and counters.
struct DronePerceptionStats {
  std::int64_t frames = 0;       ///< including the initial scan
  std::int64_t scan_frames = 0;  ///< of which rendered by initialize()
  /// firstUnsafeTime() found a time: the map changed under the trajectory.
  std::int64_t blocked = 0;
  /// The map error as flown, evidence for the CHECK's epsilon: after every frame, at the drone's
  /// position, clearance() less the true clearance (ground truth, for the record only), where
  /// the true clearance is below 1 m and clearance() exact. Its maximum (-inf: no sample) and
  /// the number of samples.
  double map_error_max_m = -std::numeric_limits<double>::infinity();
  std::int64_t map_error_samples = 0;
  std::vector<double> frame_ms;  ///< render + fuse + ESDF, one per frame
  std::vector<double> render_ms;
  std::vector<double> fuse_ms;
  std::vector<double> esdf_ms;
};

/// Wall-clock reader in seconds.
using PerceptionClock = std::function<double()>;

/// Yaw of a body rotation: heading of its x axis projected on the horizontal plane.
double yawOf(const Mat3& world_from_body);

class DronePerception final : public sim::OnboardSensor {
 public:
  DronePerception(const DronePerception&) = delete;  // clearance_ and known_ point into map_
  DronePerception& operator=(const DronePerception&) = delete;
  /// `obstacles` (what the camera sees) must outlive this object; the map covers `bounds` at
  /// `resolution_m`. Throws UsageError on invalid camera or fusion options.
  DronePerception(const DronePerceptionOptions& options,
                  const std::vector<map::Obstacle>* obstacles, const map::Bounds& bounds,
                  double resolution_m, PerceptionClock clock = {});

  [[nodiscard]] double periodS() const override { return camera_.periodS(); }
  void initialize(TimeS t0, const sim::QuadState& state) override;
  void sense(TimeS t, const sim::QuadState& state) override;
  /// The first sample of `trajectory` in [t, end] (every check_step_s, and the end) where the
  /// clearance() of the map is below the required clearance (required_clearance_m, relaxed from
  /// the clearance at t), or within known_window_s of t, knownClearance() is; nothing if there
  /// is none.
  [[nodiscard]] std::optional<TimeS> firstUnsafeTime(const traj::UniformBspline& trajectory,
                                                     TimeS t) override;

  /// Renders and fuses one frame from `position` looking along `yaw_rad` (level).
  void frame(const Vec3& position, double yaw_rad);

  [[nodiscard]] const FusedMap& map() const { return map_; }
  /// Clearance to the boxes of the map's occupied voxels (the CHECK's field with perception),
  /// exact below required_clearance_m + one voxel.
  [[nodiscard]] const map::BoxClearance& clearance() const { return clearance_; }
  /// The same, counting unobserved voxels as occupied (the CHECK's known field).
  [[nodiscard]] const map::BoxClearance& knownClearance() const { return known_; }
  [[nodiscard]] const DepthCamera& camera() const { return camera_; }
  [[nodiscard]] const DronePerceptionStats& stats() const { return stats_; }
  [[nodiscard]] const DronePerceptionOptions& options() const { return options_; }

 private:
  [[nodiscard]] double now() const { return clock_ ? clock_() : 0.0; }

  DronePerceptionOptions options_;
  const std::vector<map::Obstacle>* obstacles_;
  map::Bounds bounds_;
  DepthCamera camera_;
  FusedMap map_;
  map::BoxClearance clearance_;  // over map_
  map::BoxClearance known_;      // over map_ and its observation flags
  Rng rng_;
  PerceptionClock clock_;
  DronePerceptionStats stats_;
};

}  // namespace swarmplan::perception
