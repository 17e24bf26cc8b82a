#include "swarmplan/setup/world_maps.h"

namespace swarmplan::setup {

WorldMaps buildMaps(const map::WorldMap& world, double inflation_m) {
  WorldMaps m;
  m.inflated = std::make_unique<map::OccupancyGrid>(map::rasterize(world, inflation_m));
  m.esdf = std::make_unique<map::Esdf>(map::rasterize(world, 0.0));
  m.exact = std::make_unique<map::ObstacleField>(world.obstacles, world.bounds);
  return m;
}

WorldMaps buildMaps(const config::Scenario& s) { return buildMaps(s.world, mapInflationM(s)); }

double mapInflationM(const config::Scenario& s) {
  return s.vehicle.planningRadiusM() + s.planner.safety_margin_m;
}

}  // namespace swarmplan::setup
