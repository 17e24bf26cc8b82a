// The scenario's `perception` section turned into per-drone sensing for the simulator, and the
// summary.json block that reports it (frames, wall time per frame, map quality against ground
// truth).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swarmplan/config/scenario.h"
#include "swarmplan/map/occupancy_grid.h"
#include "swarmplan/perception/drone_perception.h"
#include "swarmplan/sim/heading_reference.h"

namespace swarmplan::run {

/// Camera, fusion and scan options of drone `id`: the map inflation is the ground-truth map's
/// (vehicle.radius_m + planner.safety_margin_m) and the noise stream depends on the simulation
/// seed and the drone.
perception::DronePerceptionOptions dronePerceptionOptions(const config::Scenario& s, int id);

/// Heading reference options from perception.max_yaw_rate_dps and yaw_lookahead_s.
sim::HeadingOptions headingOptions(const config::Scenario& s);

/// Initial yaw of drone `id`: towards its goal (0 when the goal is straight above or below).
double initialYaw(const config::Scenario& s, int id);

/// summary.json "perception": {enabled: false} when off; else the camera and fusion settings,
/// frame counts, wall time per frame (median/p99 of render + fuse + ESDF, and each part) and per
/// drone the map's known fraction and its disagreement with `truth` (the ground-truth occupancy,
/// not inflated) on observed voxels.
/// Top view of drone `id`'s own map over the true obstacles (grey): per x-y column of the layers
/// within 0.5 m of the drone's start height, occupied (red) if any voxel is, else observed free
/// (light blue), else unknown (blank); plus the path it flew. Throws when the PNG cannot be
/// written.
void drawDroneMap(const config::Scenario& s, const perception::FusedMap& m, int id,
                  const Path& flown, const std::string& png_path);

nlohmann::json perceptionSummary(const config::Scenario& s,
                                 const std::vector<const perception::DronePerception*>& drones,
                                 const map::OccupancyGrid& truth);

}  // namespace swarmplan::run
