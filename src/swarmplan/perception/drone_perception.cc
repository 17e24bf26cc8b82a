#include "swarmplan/perception/drone_perception.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "swarmplan/common/check.h"
#include "swarmplan/optim/trajectory_checks.h"

namespace swarmplan::perception {

double yawOf(const Mat3& world_from_body) {
  return std::atan2(world_from_body(1, 0), world_from_body(0, 0));
}

DronePerception::DronePerception(const DronePerceptionOptions& options,
                                 const std::vector<map::Obstacle>* obstacles,
                                 const map::Bounds& bounds, double resolution_m,
                                 PerceptionClock clock)
    : options_(options),
      obstacles_(obstacles),
      bounds_(bounds),
      camera_(options.camera),
      map_(bounds, resolution_m, options.fusion),
      clearance_(&map_.esdf(), options.required_clearance_m + resolution_m),
      known_(&map_.esdf(), options.required_clearance_m + resolution_m, &map_.observationFlags(),
             FusedMap::kObservedFlag),
      rng_(options.noise_seed),
      clock_(std::move(clock)) {
  SP_CHECK(obstacles_ != nullptr, "perception needs the obstacles the camera sees");
  clearance_.setSubBoxes(&map_.hitBoxes());
  known_.setSubBoxes(&map_.hitBoxes());
  SP_CHECK(options_.initial_scan_frames >= 1, "initial scan frames {} must be >= 1",
           options_.initial_scan_frames);
}

void DronePerception::frame(const Vec3& position, double yaw_rad) {
  const double t0 = now();
  const DepthImage image =
      camera_.render(position, cameraRotation(yaw_rad), *obstacles_, bounds_, rng_);
  const double t1 = now();
  map_.fuseFrame(image);
  const double t2 = now();
  map_.updateDistanceField();
  const double t3 = now();
  ++stats_.frames;
  if (clock_) {
    stats_.render_ms.push_back((t1 - t0) * 1e3);
    stats_.fuse_ms.push_back((t2 - t1) * 1e3);
    stats_.esdf_ms.push_back((t3 - t2) * 1e3);
    stats_.frame_ms.push_back((t3 - t0) * 1e3);
  }
}

void DronePerception::initialize(TimeS /*t0*/, const sim::QuadState& state) {
  if (options_.start_free_radius_m > 0.0) {
    map_.markFree(state.position, options_.start_free_radius_m);
  }
  const double yaw0 = yawOf(state.rotation);
  const int n = options_.initial_scan_frames;
  for (int k = 0; k < n; ++k) {
    frame(state.position, yaw0 + 2.0 * std::numbers::pi * k / n);
    ++stats_.scan_frames;
  }
}

void DronePerception::sense(TimeS /*t*/, const sim::QuadState& state) {
  frame(state.position, yawOf(state.rotation));
  const double truth = map::signedDistance(*obstacles_, state.position);
  if (truth < 1.0) {
    const double seen = clearance_.distance(state.position);
    if (seen < clearance_.exactBelowM()) {
      stats_.map_error_max_m = std::max(stats_.map_error_max_m, seen - truth);
      ++stats_.map_error_samples;
    }
  }
}

std::optional<TimeS> DronePerception::firstUnsafeTime(const traj::UniformBspline& trajectory,
                                                      TimeS t) {
  const double end = trajectory.endTime();
  const double from = std::max(t, trajectory.startTime());
  // From a point already closer than required, that point's clearance (less 1 cm) is required:
  // the committed trajectory was checked with the escape rule from its own start.
  const auto ruleIn = [&](const map::DistanceField& f, double required_m, double floor_m) {
    return optim::ClearanceRule{required_m, floor_m, f.distance(trajectory.position(from)), 0.0,
                                from};
  };
  const optim::ClearanceRule rule =
      ruleIn(clearance_, options_.required_clearance_m, options_.floor_clearance_m);
  const bool watch_known = options_.known_window_s > 0.0;
  const optim::ClearanceRule known_rule =
      watch_known ? ruleIn(known_, options_.known_clearance_m, options_.known_floor_clearance_m)
                  : rule;
  for (double s = from;; s += options_.check_step_s) {
    const double at = std::min(s, end);
    const Vec3 p = trajectory.position(at);
    const bool unsafe =
        clearance_.distance(p) < rule.at(at) ||
        (watch_known && at <= from + options_.known_window_s && known_.distance(p) < known_rule.at(at));
    if (unsafe) {
      ++stats_.blocked;
      return at;
    }
    if (at >= end) return std::nullopt;
  }
}

}  // namespace swarmplan::perception
