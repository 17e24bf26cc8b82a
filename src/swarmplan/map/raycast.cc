#include "swarmplan/map/raycast.h"

#include <cmath>
#include <cstdlib>
#include <limits>

#include "swarmplan/common/check.h"

namespace swarmplan::map {
namespace {

// Amanatides-Woo traversal; visit(idx, t) receives each voxel with the segment parameter
// t in [0, 1] at which the segment enters it (0 for the first voxel). Indices may lie outside
// the grid. Exactly |end - start|_1 steps are taken, one axis at a time, so consecutive voxels
// are face neighbours and the walk always ends in the voxel of b.
template <typename Visit>
bool walk(const OccupancyGrid& grid, const Vec3& a, const Vec3& b, Visit&& visit) {
  SP_CHECK(a.allFinite() && b.allFinite(), "segment ({}, {}, {}) -> ({}, {}, {}) is not finite",
           a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
  const double inv_res = 1.0 / grid.resolution();
  const Vec3 u0 = (a - grid.bounds().min) * inv_res;
  const Vec3 du = (b - a) * inv_res;
  Vec3i idx = grid.toIndex(a);
  const Vec3i end = grid.toIndex(b);

  constexpr double kInf = std::numeric_limits<double>::infinity();
  int step[3];
  int remaining[3];
  double t_max[3];
  double t_delta[3];
  for (int ax = 0; ax < 3; ++ax) {
    const int diff = end[ax] - idx[ax];
    remaining[ax] = std::abs(diff);
    step[ax] = diff >= 0 ? 1 : -1;
    if (du[ax] > 0.0) {
      t_delta[ax] = 1.0 / du[ax];
      t_max[ax] = (idx[ax] + 1 - u0[ax]) * t_delta[ax];
    } else if (du[ax] < 0.0) {
      t_delta[ax] = -1.0 / du[ax];
      t_max[ax] = (u0[ax] - idx[ax]) * t_delta[ax];
    } else {
      t_delta[ax] = kInf;
      t_max[ax] = kInf;
    }
  }

  if (!visit(idx, 0.0)) return false;
  // 64-bit: far-away endpoints saturate at +-1e9 voxels per axis.
  for (long long left = static_cast<long long>(remaining[0]) + remaining[1] + remaining[2];
       left > 0; --left) {
    int ax = -1;
    for (int c = 0; c < 3; ++c) {
      if (remaining[c] > 0 && (ax < 0 || t_max[c] < t_max[ax])) ax = c;
    }
    idx[ax] += step[ax];
    const double t = std::min(1.0, std::max(0.0, t_max[ax]));
    t_max[ax] += t_delta[ax];
    --remaining[ax];
    if (!visit(idx, t)) return false;
  }
  return true;
}

}  // namespace

bool traverse(const OccupancyGrid& grid, const Vec3& a, const Vec3& b,
              const std::function<bool(const Vec3i&)>& visit) {
  return walk(grid, a, b, [&](const Vec3i& idx, double) { return visit(idx); });
}

bool lineOfSight(const OccupancyGrid& grid, const Vec3& a, const Vec3& b) {
  return walk(grid, a, b, [&](const Vec3i& idx, double) { return !grid.occupied(idx); });
}

std::optional<Vec3> castRay(const OccupancyGrid& grid, const Vec3& origin, const Vec3& dir,
                            double max_range_m) {
  const double len = dir.norm();
  SP_CHECK(std::isfinite(len) && len > 0.0, "ray direction ({}, {}, {}) must be non-zero", dir.x(),
           dir.y(), dir.z());
  SP_CHECK(std::isfinite(max_range_m) && max_range_m >= 0.0, "max range {} m must be >= 0",
           max_range_m);
  const Vec3 end = origin + dir * (max_range_m / len);
  std::optional<Vec3> hit;
  walk(grid, origin, end, [&](const Vec3i& idx, double t) {
    if (!grid.occupied(idx)) return true;
    hit = origin + t * (end - origin);
    return false;
  });
  return hit;
}

}  // namespace swarmplan::map
