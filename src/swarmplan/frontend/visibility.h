// Segment visibility on the inflated occupancy grid, as used by every front-end algorithm.
// Visits exactly the voxels map::lineOfSight visits (the same Amanatides & Woo arithmetic, so the
// answers agree bit for bit; a test checks it), but is specialised for the hot loops of the
// planners: the end voxels are tested first (cheap rejection), the walk steps a linear voxel
// index (the walk stays inside the box of the two end voxels, so no bounds checks are needed),
// and nothing is allocated or called per voxel.
#pragma once

#include <cstdint>

#include "swarmplan/common/types.h"
#include "swarmplan/map/occupancy_grid.h"

namespace swarmplan::frontend {

class VisibilityChecker {
 public:
  /// Keeps a reference to `grid`; the grid must outlive the checker and keep its size.
  explicit VisibilityChecker(const map::OccupancyGrid& grid);

  [[nodiscard]] const map::OccupancyGrid& grid() const { return *grid_; }
  [[nodiscard]] double resolution() const { return resolution_; }

  /// True when the voxel containing p is free and inside the grid.
  [[nodiscard]] bool free(const Vec3& p) const {
    Vec3i idx;
    return voxelOf(p, &idx) && data_[linear(idx)] == 0;
  }
  /// True when every voxel the segment a->b crosses is free and inside the grid (early exit at
  /// the first occupied one). Non-finite end points are never visible.
  [[nodiscard]] bool visible(const Vec3& a, const Vec3& b) const;

 private:
  /// The voxel of p (as OccupancyGrid::toIndex); false when it is outside the grid.
  bool voxelOf(const Vec3& p, Vec3i* idx) const;
  [[nodiscard]] std::int64_t linear(const Vec3i& idx) const {
    return idx.x() + stride_[1] * idx.y() + stride_[2] * idx.z();
  }

  const map::OccupancyGrid* grid_;
  const std::uint8_t* data_;
  Vec3 min_;
  Vec3 max_;
  double resolution_;
  double inv_resolution_;
  int size_[3];
  std::int64_t stride_[3];
};

}  // namespace swarmplan::frontend
