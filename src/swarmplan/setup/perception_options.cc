#include "swarmplan/setup/perception_options.h"

#include <cmath>
#include <numbers>

#include "swarmplan/setup/drone_options.h"
#include "swarmplan/setup/world_maps.h"

namespace swarmplan::setup {

perception::DronePerceptionOptions dronePerceptionOptions(const config::Scenario& s, int id) {
  perception::DronePerceptionOptions o;
  o.camera = s.perception.camera;
  o.fusion = s.perception.fusion;
  // The front end's grid: the ground-truth map's inflation plus the map error, so that its
  // paths keep the clearance the CHECK asks of the box distance.
  o.fusion.inflation_m = mapInflationM(s) + mapErrorM(s);
  o.initial_scan_frames = s.perception.initial_scan_frames;
  o.start_free_radius_m = s.perception.start_free_radius_m;
  const planner::PlannerOptions popt = plannerOptions(s);  // the CHECK threshold
  o.required_clearance_m = popt.requiredClearanceM();
  o.floor_clearance_m = popt.floorClearanceM();
  o.known_window_s = popt.known_window_s;
  o.known_clearance_m = popt.knownClearanceM();
  o.known_floor_clearance_m = popt.knownFloorClearanceM();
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

}  // namespace swarmplan::setup
