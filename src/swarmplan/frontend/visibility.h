// Segment visibility on the inflated occupancy grid, as used by every front-end algorithm.
// Exactly map::lineOfSight (Amanatides & Woo voxel traversal: visible when every voxel the
// segment passes through, including both end voxels, is free and inside the grid), with a cheap
// early rejection on the end voxel before the walk.
#pragma once

#include "swarmplan/common/types.h"
#include "swarmplan/map/occupancy_grid.h"

namespace swarmplan::frontend {

class VisibilityChecker {
 public:
  /// Keeps a reference to `grid`; the grid must outlive the checker.
  explicit VisibilityChecker(const map::OccupancyGrid& grid) : grid_(&grid) {}

  [[nodiscard]] const map::OccupancyGrid& grid() const { return *grid_; }
  [[nodiscard]] double resolution() const { return grid_->resolution(); }

  /// True when the voxel containing p is free and inside the grid.
  [[nodiscard]] bool free(const Vec3& p) const { return !grid_->occupiedAt(p); }
  /// True when every voxel the segment a->b crosses is free (early exit at the first occupied).
  /// a and b must be finite.
  [[nodiscard]] bool visible(const Vec3& a, const Vec3& b) const;

 private:
  const map::OccupancyGrid* grid_;
};

}  // namespace swarmplan::frontend
