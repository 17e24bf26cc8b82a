// Euclidean signed distance field over an OccupancyGrid, built with exact 1-D lower-envelope
// distance transforms along x, y and z (Felzenszwalb & Huttenlocher 2012).
// Voxel values: for a free voxel, the distance from its centre to the nearest occupied voxel
// centre; for an occupied voxel, minus the distance to the nearest free voxel centre. Only voxels
// of the grid count (no obstacle at all: about +1e5 voxels, large but finite). Queries
// interpolate trilinearly between voxel centres and return the analytic gradient of that
// interpolant. A query outside the grid is clamped to the nearest in-grid point (the gradient
// component along a clamped axis is zero); leaving the bounds is policed by the occupancy grid.
#pragma once

#include <vector>

#include "swarmplan/common/types.h"
#include "swarmplan/map/distance_field.h"
#include "swarmplan/map/occupancy_grid.h"

namespace swarmplan::map {

class Esdf final : public DistanceField {
 public:
  /// Builds the full field of `grid`. The grid is copied, so the Esdf owns its data.
  explicit Esdf(OccupancyGrid grid);

  /// Recomputes the whole field from the current grid.
  void rebuild();
  /// Replaces the occupancy of voxels and recomputes only the affected sub-box: the changed box
  /// [lo, hi] (inclusive voxel indices) grown by `margin_voxels` (distances beyond the margin
  /// are unaffected by changes farther than the margin, so results inside the box are exact up
  /// to the margin). Used after per-drone map updates. Approximation: the transforms see only the
  /// grid inside the grown box, so a voxel of [lo, hi] is exact when its nearest occupied voxel
  /// (nearest free voxel, if occupied) lies within margin_voxels * resolution; otherwise its value
  /// may be too large in magnitude. Voxels outside the grown box keep their old values.
  void updateBox(const Vec3i& lo, const Vec3i& hi, int margin_voxels);
  /// Mutable access to the grid for local edits followed by updateBox().
  OccupancyGrid& mutableGrid() { return grid_; }
  [[nodiscard]] const OccupancyGrid& grid() const { return grid_; }

  /// Value stored at a voxel centre (metres). idx must be inside the grid.
  [[nodiscard]] double voxelDistance(const Vec3i& idx) const;
  [[nodiscard]] double distance(const Vec3& p) const override;
  double distanceAndGradient(const Vec3& p, Vec3* grad) const override;

 private:
  // Runs the three 1-D passes on the inclusive voxel box [lo, hi] using only grid data inside it
  // and writes dist_m_ there.
  void computeBox(const Vec3i& lo, const Vec3i& hi);

  OccupancyGrid grid_;
  std::vector<float> dist_m_;  // one value per voxel, OccupancyGrid::linear order
  // Scratch, reused between builds: squared voxel distances to the nearest occupied / free voxel
  // (per voxel) and one line of the 1-D lower-envelope transform (longest axis).
  std::vector<float> sq_to_occupied_;
  std::vector<float> sq_to_free_;
  std::vector<double> line_f_;
  std::vector<double> line_z_;
  std::vector<int> line_v_;
};

}  // namespace swarmplan::map
