#include "swarmplan/run/flight_picture.h"

#include <fmt/format.h>

#include <cmath>

#include "swarmplan/viz/top_view.h"

namespace swarmplan::run {

void drawFlight(const config::Scenario& s, const std::vector<Path>& paths, const std::string& file,
                const std::string& title) {
  viz::TopView view(s.world.bounds, 25.0);
  view.drawObstacles(s.world);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    view.drawPath(paths[i], viz::agentColor(static_cast<int>(i)), 2.5);
  }
  for (const auto& a : s.agents) {
    view.drawStart(a.start, viz::agentColor(a.id), std::to_string(a.id));
    view.drawGoal(a.goal, viz::agentColor(a.id));
  }
  view.drawScaleBar();
  view.drawTitle(title);
  view.save(file);
}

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

}  // namespace swarmplan::run
