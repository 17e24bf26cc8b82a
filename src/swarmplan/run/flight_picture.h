// The pictures of a run directory: flight.png (every drone's flown path) and, with perception,
// perception_map.png (what one drone's own map held at the end).
#pragma once

#include <string>
#include <vector>

#include "swarmplan/common/types.h"
#include "swarmplan/config/scenario.h"
#include "swarmplan/perception/fused_map.h"

namespace swarmplan::run {

/// flight.png: the world, the flown paths, starts and goals, with a title line.
void drawFlight(const config::Scenario& s, const std::vector<Path>& paths, const std::string& file,
                const std::string& title);

/// Top view of drone `id`'s own map over the true obstacles (grey): per x-y column of the layers
/// within 0.5 m of the drone's start height, occupied (red) if any voxel is, else observed free
/// (light blue), else unknown (blank); plus the path it flew. Throws when the PNG cannot be
/// written.
void drawDroneMap(const config::Scenario& s, const perception::FusedMap& m, int id,
                  const Path& flown, const std::string& png_path);

}  // namespace swarmplan::run
