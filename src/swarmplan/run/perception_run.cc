#include "swarmplan/run/perception_run.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "swarmplan/common/stats.h"
#include "swarmplan/run/scenario_run.h"
#include "swarmplan/viz/top_view.h"

namespace swarmplan::run {
namespace {

nlohmann::json timing(const std::vector<double>& ms) {
  return {{"median", median(ms)}, {"p99", quantile(ms, 0.99)}, {"count", ms.size()}};
}

/// Known fraction and disagreement with the ground truth over the voxels a drone observed.
nlohmann::json mapQuality(const perception::FusedMap& m, const map::OccupancyGrid& truth,
                          const std::vector<map::Obstacle>& obstacles) {
  const Vec3i& n = truth.size();
  std::int64_t known = 0, occupied = 0, false_free = 0, false_occupied = 0, truth_seen = 0;
  double false_free_depth = 0.0;  // deepest false-free voxel centre below an obstacle surface
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        const Vec3i idx(i, j, k);
        const perception::VoxelState st = m.state(idx);
        if (st == perception::VoxelState::kUnknown) continue;
        ++known;
        const bool occ = truth.occupied(idx);
        truth_seen += occ ? 1 : 0;
        if (st == perception::VoxelState::kOccupied) {
          ++occupied;
          false_occupied += occ ? 0 : 1;
        } else if (occ) {
          ++false_free;
          false_free_depth =
              std::max(false_free_depth, -map::signedDistance(obstacles, truth.toCenter(idx)));
        }
      }
    }
  }
  const auto total = static_cast<double>(truth.voxelCount());
  return {{"known_fraction", static_cast<double>(known) / total},
          {"known_voxels", known},
          {"occupied_voxels", occupied},
          {"observed_true_occupied_voxels", truth_seen},
          {"false_free_voxels", false_free},
          {"false_free_max_depth_m", false_free_depth},
          {"false_occupied_voxels", false_occupied}};
}

}  // namespace

void drawDroneMap(const config::Scenario& s, const perception::FusedMap& m, int id,
                  const Path& flown, const std::string& png_path) {
  viz::TopView view(s.world.bounds, 25.0);
  view.drawObstacles(s.world);
  const map::OccupancyGrid& grid = m.occupancy();
  const Vec3i& n = grid.size();
  const double z0 = s.agents.at(static_cast<std::size_t>(id)).start.z();
  const double r = 0.5 * grid.resolution();
  for (int j = 0; j < n.y(); ++j) {
    for (int i = 0; i < n.x(); ++i) {
      bool occupied = false, free = false;
      for (int k = 0; k < n.z(); ++k) {
        const Vec3i idx(i, j, k);
        if (std::abs(grid.toCenter(idx).z() - z0) > 0.5) continue;
        const perception::VoxelState st = m.state(idx);
        occupied = occupied || st == perception::VoxelState::kOccupied;
        free = free || st == perception::VoxelState::kFree;
      }
      if (!occupied && !free) continue;
      const Vec3 c = grid.toCenter(Vec3i(i, j, 0));
      view.drawCircle(c, r, occupied ? viz::Rgb{0.85, 0.1, 0.1} : viz::Rgb{0.55, 0.75, 0.95},
                      occupied ? 0.9 : 0.5);
    }
  }
  view.drawPath(flown, viz::agentColor(id), 2.5);
  const auto& a = s.agents.at(static_cast<std::size_t>(id));
  view.drawStart(a.start, viz::agentColor(id), std::to_string(id));
  view.drawGoal(a.goal, viz::agentColor(id));
  view.drawScaleBar();
  view.drawTitle(
      fmt::format("{}: drone {}'s own map, z {:.1f} +- 0.5 m: occupied red, seen free blue, true "
                  "obstacles grey",
                  s.name, id, z0));
  view.save(png_path);
}

perception::DronePerceptionOptions dronePerceptionOptions(const config::Scenario& s, int id) {
  perception::DronePerceptionOptions o;
  o.camera = s.perception.camera;
  o.fusion = s.perception.fusion;
  o.fusion.inflation_m = s.vehicle.radius_m + s.planner.safety_margin_m;
  o.initial_scan_frames = s.perception.initial_scan_frames;
  o.start_free_radius_m = s.perception.start_free_radius_m;
  const planner::PlannerOptions popt = plannerOptions(s);  // the CHECK threshold
  o.required_clearance_m = popt.requiredClearanceM();
  o.floor_clearance_m = popt.floorClearanceM();
  o.noise_seed = (s.simulation.seed * 0x9E3779B97F4A7C15ULL) ^
                 (0xC0FFEEULL + 7919ULL * static_cast<std::uint64_t>(id));
  return o;
}

sim::HeadingOptions headingOptions(const config::Scenario& s) {
  sim::HeadingOptions h;
  h.max_yaw_rate_rps = s.perception.max_yaw_rate_dps * std::numbers::pi / 180.0;
  h.lookahead_s = s.perception.yaw_lookahead_s;
  return h;
}

double initialYaw(const config::Scenario& s, int id) {
  const auto& a = s.agents.at(static_cast<std::size_t>(id));
  const Vec3 d = a.goal - a.start;
  return std::hypot(d.x(), d.y()) > 1e-9 ? std::atan2(d.y(), d.x()) : 0.0;
}

nlohmann::json perceptionSummary(const config::Scenario& s,
                                 const std::vector<const perception::DronePerception*>& drones,
                                 const map::OccupancyGrid& truth) {
  if (!s.perception.enabled) return {{"enabled", false}};
  const auto& c = s.perception.camera;
  const auto& f = s.perception.fusion;
  std::vector<double> frame, render, fuse, esdf;
  std::int64_t frames = 0;
  nlohmann::json agents = nlohmann::json::array();
  for (std::size_t i = 0; i < drones.size(); ++i) {
    const auto& st = drones[i]->stats();
    frames += st.frames;
    frame.insert(frame.end(), st.frame_ms.begin(), st.frame_ms.end());
    render.insert(render.end(), st.render_ms.begin(), st.render_ms.end());
    fuse.insert(fuse.end(), st.fuse_ms.begin(), st.fuse_ms.end());
    esdf.insert(esdf.end(), st.esdf_ms.begin(), st.esdf_ms.end());
    nlohmann::json a = mapQuality(drones[i]->map(), truth, s.world.obstacles);
    a["id"] = i;
    a["frames"] = st.frames;
    a["blocked_trajectories"] = st.blocked;
    agents.push_back(a);
  }
  return {{"enabled", true},
          {"camera",
           {{"width_px", c.width_px},
            {"height_px", c.height_px},
            {"fov_deg", c.horizontal_fov_deg},
            {"range_m", c.max_range_m},
            {"rate_hz", c.rate_hz},
            {"noise_stddev_m", c.noise_stddev_m},
            {"noise_stddev_per_m", c.noise_stddev_per_m}}},
          {"fusion",
           {{"unknown", config::toString(f.unknown_policy)},
            {"pixel_stride", f.pixel_stride},
            {"hit_log_odds", f.hit_log_odds},
            {"miss_log_odds", f.miss_log_odds},
            {"occupied_threshold_log_odds", f.occupied_threshold_log_odds},
            {"inflation_m", s.vehicle.radius_m + s.planner.safety_margin_m}}},
          {"initial_scan_frames", s.perception.initial_scan_frames},
          {"start_free_radius_m", s.perception.start_free_radius_m},
          {"frames", frames},
          {"frame_ms", timing(frame)},
          {"render_ms", timing(render)},
          {"fuse_ms", timing(fuse)},
          {"esdf_ms", timing(esdf)},
          {"timing_note", "wall time per frame, not charged to simulated time"},
          {"agents", agents}};
}

}  // namespace swarmplan::run
