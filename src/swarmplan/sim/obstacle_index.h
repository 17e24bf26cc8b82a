// map::signedDistance(obstacles, p) through a uniform grid over the obstacles' bounding boxes
// (common/spatial_grid.h): the same value (the minimum over the same per-obstacle distances),
// found by looking at the obstacles near p only. The simulator measures every drone's obstacle
// clearance at the control rate; over the whole list that is O(drones x obstacles), which grows
// as N^2 in a forest whose size grows with N.
#pragma once

#include <vector>

#include "swarmplan/common/spatial_grid.h"
#include "swarmplan/map/obstacles.h"

namespace swarmplan::sim {

class ObstacleIndex {
 public:
  /// Indexes `obstacles` (kept by reference: they must outlive the index) in cells of cell_m.
  explicit ObstacleIndex(const std::vector<map::Obstacle>& obstacles, double cell_m = 2.0);

  /// Exactly map::signedDistance(obstacles, p) (+infinity without obstacles). Thread-safe.
  [[nodiscard]] double signedDistance(const Vec3& p) const;

 private:
  const std::vector<map::Obstacle>& obstacles_;
  BoxGrid grid_;
};

}  // namespace swarmplan::sim
