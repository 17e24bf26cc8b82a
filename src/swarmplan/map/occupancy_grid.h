// Dense 3-D occupancy grid over the world bounds. Voxel (i, j, k) covers
// [min + idx * res, min + (idx + 1) * res) and its centre is min + (idx + 0.5) * res.
// Everything outside the bounds counts as occupied.
#pragma once

#include <cstdint>
#include <vector>

#include "swarmplan/common/types.h"
#include "swarmplan/map/obstacles.h"

namespace swarmplan::map {

class OccupancyGrid {
 public:
  /// Empty (all free) grid. Throws UsageError for resolution <= 0 or empty bounds.
  OccupancyGrid(const Bounds& bounds, double resolution_m);

  [[nodiscard]] const Bounds& bounds() const { return bounds_; }
  [[nodiscard]] double resolution() const { return resolution_; }
  /// Number of voxels along x, y, z.
  [[nodiscard]] const Vec3i& size() const { return size_; }
  [[nodiscard]] std::size_t voxelCount() const { return occupied_.size(); }

  [[nodiscard]] bool inside(const Vec3i& idx) const {
    return idx.x() >= 0 && idx.y() >= 0 && idx.z() >= 0 && idx.x() < size_.x() &&
           idx.y() < size_.y() && idx.z() < size_.z();
  }
  /// Voxel containing p (may lie outside the grid; a point on the max face maps to the last
  /// voxel). When the extent is not a multiple of the resolution the last voxel overhangs max.
  [[nodiscard]] Vec3i toIndex(const Vec3& p) const;
  /// Centre of voxel idx.
  [[nodiscard]] Vec3 toCenter(const Vec3i& idx) const;
  /// x fastest, then y, then z.
  [[nodiscard]] std::size_t linear(const Vec3i& idx) const {
    return static_cast<std::size_t>(idx.x()) +
           static_cast<std::size_t>(size_.x()) *
               (static_cast<std::size_t>(idx.y()) +
                static_cast<std::size_t>(size_.y()) * static_cast<std::size_t>(idx.z()));
  }

  /// Occupancy of a voxel; true outside the grid.
  [[nodiscard]] bool occupied(const Vec3i& idx) const {
    return !inside(idx) || occupied_[linear(idx)] != 0;
  }
  /// Occupancy at a point; true outside the bounds.
  [[nodiscard]] bool occupiedAt(const Vec3& p) const {
    return !bounds_.contains(p) || occupied(toIndex(p));
  }
  void set(const Vec3i& idx, bool occupied);
  void clear();

  /// Marks every voxel whose centre lies within `inflation_m` of (or inside) an obstacle.
  void addObstacles(const std::vector<Obstacle>& obstacles, double inflation_m);

  [[nodiscard]] const std::vector<std::uint8_t>& data() const { return occupied_; }
  /// Names this grid's contents: a value no other contents of any grid had (a copy shares its
  /// source's until either changes). For caches of what was computed on a grid (astar.h).
  /// After a set() it draws a new value: call it from the thread that changes the grid (a grid
  /// only read, shared by threads, never draws).
  [[nodiscard]] std::uint64_t revision() const {
    if (changed_) touch();
    return revision_;
  }

 private:
  void touch() const;  ///< a new revision
  Bounds bounds_;
  double resolution_;
  Vec3i size_;
  std::vector<std::uint8_t> occupied_;
  mutable std::uint64_t revision_ = 0;
  mutable bool changed_ = false;  ///< set() since the last revision drawn
};

/// Grid of `world` at its resolution with every obstacle inflated by `inflation_m`.
OccupancyGrid rasterize(const WorldMap& world, double inflation_m);

}  // namespace swarmplan::map
