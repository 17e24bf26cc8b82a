// summary.json "perception" of a simulated run: the camera and fusion settings, frame counts,
// wall time per frame and each drone's map quality against the ground truth.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "swarmplan/config/scenario.h"
#include "swarmplan/map/occupancy_grid.h"
#include "swarmplan/perception/drone_perception.h"

namespace swarmplan::run {

/// {enabled: false} when off; else the camera and fusion settings, frame counts, wall time per
/// frame (median/p99 of render + fuse + ESDF, and each part) and per drone the map's known
/// fraction and its disagreement with `truth` (the ground-truth occupancy, not inflated) on
/// observed voxels.
nlohmann::json perceptionSummary(const config::Scenario& s,
                                 const std::vector<const perception::DronePerception*>& drones,
                                 const map::OccupancyGrid& truth);

}  // namespace swarmplan::run
