#include "swarmplan/sim/obstacle_index.h"

#include <algorithm>
#include <limits>

namespace swarmplan::sim {

ObstacleIndex::ObstacleIndex(const std::vector<map::Obstacle>& obstacles, double cell_m)
    : obstacles_(obstacles) {
  std::vector<BoxGrid::Box> boxes;
  boxes.reserve(obstacles.size());
  for (const auto& o : obstacles) {
    const map::Box b = map::boundingBox(o);
    boxes.push_back({b.min, b.max});
  }
  grid_ = BoxGrid(boxes, cell_m);
}

double ObstacleIndex::signedDistance(const Vec3& p) const {
  if (grid_.empty()) return std::numeric_limits<double>::infinity();
  // Every obstacle not visited has its bounding box outside the square of half-width r around p
  // (the cells visited cover it), so its distance is at least r: once the nearest one visited is
  // within r it is the nearest of all. Each round doubles r until then or until the square
  // covers every cell.
  for (double r = grid_.cellM();; r *= 2.0) {
    double best = std::numeric_limits<double>::infinity();
    const Vec3 lo = p - Vec3(r, r, 0.0), hi = p + Vec3(r, r, 0.0);
    grid_.visit(lo, hi, [&](int id) {
      best = std::min(best, map::signedDistance(obstacles_[static_cast<std::size_t>(id)], p));
    });
    if (best <= r || grid_.coversAll(lo, hi)) return best;
  }
}

}  // namespace swarmplan::sim
