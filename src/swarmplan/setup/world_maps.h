// The ground-truth maps of a scenario's world, as every planner of a run (simulated or real time)
// gets them.
#pragma once

#include <memory>

#include "swarmplan/config/scenario.h"
#include "swarmplan/map/esdf.h"
#include "swarmplan/map/obstacle_field.h"
#include "swarmplan/map/obstacles.h"
#include "swarmplan/map/occupancy_grid.h"

namespace swarmplan::setup {

/// The ground-truth maps: shared by every planner with perception off; with perception on, each
/// drone plans on its own fused map and these only score the maps (summary "perception").
struct WorldMaps {
  std::unique_ptr<map::OccupancyGrid> inflated;  ///< obstacles inflated by radius + margin
  std::unique_ptr<map::Esdf> esdf;               ///< ESDF of the obstacles (not inflated)
  std::unique_ptr<map::ObstacleField> exact;     ///< exact distance to the shapes, for CHECK
};
WorldMaps buildMaps(const map::WorldMap& world, double inflation_m);

/// The scenario's maps inflated by mapInflationM(s).
WorldMaps buildMaps(const config::Scenario& s);

/// Inflation of the planning maps: vehicle.planningRadiusM() + planner.safety_margin_m.
double mapInflationM(const config::Scenario& s);

}  // namespace swarmplan::setup
