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
      rng_(options.noise_seed),
      clock_(std::move(clock)) {
  SP_CHECK(obstacles_ != nullptr, "perception needs the obstacles the camera sees");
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
}

std::optional<TimeS> DronePerception::firstUnsafeTime(const traj::UniformBspline& trajectory,
                                                      TimeS t) {
  const double end = trajectory.endTime();
  const map::Esdf& field = map_.esdf();
  const double from = std::max(t, trajectory.startTime());
  const double required =
      optim::relaxedClearance(options_.required_clearance_m, options_.floor_clearance_m,
                              field.distance(trajectory.position(from)));
  for (double s = from;; s += options_.check_step_s) {
    const double at = std::min(s, end);
    if (field.distance(trajectory.position(at)) < required) {
      ++stats_.blocked;
      return at;
    }
    if (at >= end) return std::nullopt;
  }
}

}  // namespace swarmplan::perception
