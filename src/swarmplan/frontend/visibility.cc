#include "swarmplan/frontend/visibility.h"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace swarmplan::frontend {

VisibilityChecker::VisibilityChecker(const map::OccupancyGrid& grid)
    : grid_(&grid),
      data_(grid.data().data()),
      min_(grid.bounds().min),
      max_(grid.bounds().max),
      resolution_(grid.resolution()),
      inv_resolution_(1.0 / grid.resolution()) {
  for (int a = 0; a < 3; ++a) size_[a] = grid.size()[a];
  stride_[0] = 1;
  stride_[1] = grid.size().x();
  stride_[2] = static_cast<std::int64_t>(grid.size().x()) * grid.size().y();
}

bool VisibilityChecker::voxelOf(const Vec3& p, Vec3i* idx) const {
  // OccupancyGrid::toIndex, inlined: floor((p - min) / resolution) (the same division, so the
  // same voxel), a point on the max face belonging to the last voxel; false outside the grid.
  for (int a = 0; a < 3; ++a) {
    const double u = std::floor((p[a] - min_[a]) / resolution_);
    if (!(u >= 0.0)) return false;  // also NaN
    if (u >= size_[a]) {
      if (u == size_[a] && p[a] <= max_[a]) {
        (*idx)[a] = size_[a] - 1;
        continue;
      }
      return false;
    }
    (*idx)[a] = static_cast<int>(u);
  }
  return true;
}

bool VisibilityChecker::visible(const Vec3& a, const Vec3& b) const {
  Vec3i ia, ib;
  if (!voxelOf(a, &ia) || !voxelOf(b, &ib)) return false;
  std::int64_t lin = linear(ia);
  const std::int64_t lin_end = linear(ib);
  if (data_[lin] != 0 || data_[lin_end] != 0) return false;

  // Same arithmetic as map::lineOfSight, so both walk through the same voxels.
  const Vec3 u0 = (a - min_) * inv_resolution_;
  const Vec3 du = (b - a) * inv_resolution_;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::int64_t step[3];
  int remaining[3];
  double t_max[3];
  double t_delta[3];
  for (int ax = 0; ax < 3; ++ax) {
    const int diff = ib[ax] - ia[ax];
    remaining[ax] = std::abs(diff);
    step[ax] = diff >= 0 ? stride_[ax] : -stride_[ax];
    if (du[ax] > 0.0) {
      t_delta[ax] = 1.0 / du[ax];
      t_max[ax] = (ia[ax] + 1 - u0[ax]) * t_delta[ax];
    } else if (du[ax] < 0.0) {
      t_delta[ax] = -1.0 / du[ax];
      t_max[ax] = (u0[ax] - ia[ax]) * t_delta[ax];
    } else {
      t_delta[ax] = kInf;
      t_max[ax] = kInf;
    }
  }
  // An axis without steps left never wins again: give it an infinite crossing time. The argmin
  // keeps the lowest axis on ties, as map::lineOfSight does.
  for (int ax = 0; ax < 3; ++ax) {
    if (remaining[ax] == 0) t_max[ax] = kInf;
  }
  int total = remaining[0] + remaining[1] + remaining[2];
  for (; total > 1; --total) {  // the last step lands on the end voxel, already checked
    int ax = t_max[1] < t_max[0] ? 1 : 0;
    if (t_max[2] < t_max[ax]) ax = 2;
    lin += step[ax];
    t_max[ax] = --remaining[ax] == 0 ? kInf : t_max[ax] + t_delta[ax];
    if (data_[lin] != 0) return false;
  }
  return true;
}

}  // namespace swarmplan::frontend
