#include "swarmplan/map/occupancy_grid.h"

#include <atomic>

#include <algorithm>
#include <cmath>

#include "swarmplan/common/check.h"

namespace swarmplan::map {
namespace {

// Voxel count along one axis: ceil(extent / resolution), ignoring floating-point noise such as
// 40 / 0.2 = 200.00000000000003.
int axisVoxels(double extent_m, double resolution_m) {
  const double n = extent_m / resolution_m;
  return std::max(1, static_cast<int>(std::ceil(n - 1e-9 * std::max(1.0, n))));
}

// Floor of a grid coordinate as an int, saturated so that huge or NaN inputs land outside the
// grid instead of invoking undefined behaviour.
int saturatedFloor(double u) {
  double f = std::floor(u);
  if (!(f >= -1e9)) f = -1e9;  // also catches NaN
  if (f > 1e9) f = 1e9;
  return static_cast<int>(f);
}

}  // namespace

OccupancyGrid::OccupancyGrid(const Bounds& bounds, double resolution_m)
    : bounds_(bounds), resolution_(resolution_m) {
  SP_CHECK(std::isfinite(resolution_m) && resolution_m > 0.0, "resolution {} m must be > 0",
           resolution_m);
  SP_CHECK(bounds.min.allFinite() && bounds.max.allFinite(), "bounds must be finite");
  const Vec3 extent = bounds.size();
  SP_CHECK((extent.array() > 0.0).all(), "empty bounds: min ({}, {}, {}) max ({}, {}, {})",
           bounds.min.x(), bounds.min.y(), bounds.min.z(), bounds.max.x(), bounds.max.y(),
           bounds.max.z());
  for (int a = 0; a < 3; ++a) size_[a] = axisVoxels(extent[a], resolution_m);
  const double count = static_cast<double>(size_.x()) * size_.y() * size_.z();
  SP_CHECK(count <= 2e9, "grid of {}x{}x{} voxels is too large", size_.x(), size_.y(), size_.z());
  occupied_.assign(static_cast<std::size_t>(count), 0);
  touch();
}

Vec3i OccupancyGrid::toIndex(const Vec3& p) const {
  Vec3i idx;
  for (int a = 0; a < 3; ++a) {
    idx[a] = saturatedFloor((p[a] - bounds_.min[a]) / resolution_);
    // A point on the max face belongs to the last voxel, not to the outside.
    if (idx[a] == size_[a] && p[a] <= bounds_.max[a]) idx[a] = size_[a] - 1;
  }
  return idx;
}

Vec3 OccupancyGrid::toCenter(const Vec3i& idx) const {
  return bounds_.min + (idx.cast<double>().array() + 0.5).matrix() * resolution_;
}

void OccupancyGrid::touch() const {
  static std::atomic<std::uint64_t> next{1};
  revision_ = next.fetch_add(1, std::memory_order_relaxed);
  changed_ = false;
}

void OccupancyGrid::set(const Vec3i& idx, bool occupied) {
  SP_CHECK(inside(idx), "voxel ({}, {}, {}) outside grid {}x{}x{}", idx.x(), idx.y(), idx.z(),
           size_.x(), size_.y(), size_.z());
  std::uint8_t& v = occupied_[linear(idx)];
  const std::uint8_t now = occupied ? 1 : 0;
  if (v != now) changed_ = true;
  v = now;
}

void OccupancyGrid::clear() {
  std::fill(occupied_.begin(), occupied_.end(), 0);
  touch();
}

void OccupancyGrid::addObstacles(const std::vector<Obstacle>& obstacles, double inflation_m) {
  SP_CHECK(std::isfinite(inflation_m) && inflation_m >= 0.0, "inflation {} m must be >= 0",
           inflation_m);
  for (const auto& obstacle : obstacles) {
    const Box bb = boundingBox(obstacle);
    // Voxels whose centre may lie in the inflated bounding box, one voxel of slack each side so
    // rounding never drops a centre lying exactly on a face; signedDistance decides.
    Vec3i lo, hi;
    for (int a = 0; a < 3; ++a) {
      const double l = (bb.min[a] - inflation_m - bounds_.min[a]) / resolution_ - 0.5;
      const double h = (bb.max[a] + inflation_m - bounds_.min[a]) / resolution_ - 0.5;
      lo[a] = std::max(0, saturatedFloor(l));
      hi[a] = std::min(size_[a] - 1, saturatedFloor(h) + 1);
    }
    if ((lo.array() > hi.array()).any()) continue;
    for (int k = lo.z(); k <= hi.z(); ++k) {
      for (int j = lo.y(); j <= hi.y(); ++j) {
        std::size_t lin = linear(Vec3i(lo.x(), j, k));
        for (int i = lo.x(); i <= hi.x(); ++i, ++lin) {
          if (occupied_[lin] != 0) continue;
          if (signedDistance(obstacle, toCenter(Vec3i(i, j, k))) <= inflation_m) {
            occupied_[lin] = 1;
          }
        }
      }
    }
  }
  touch();
}

OccupancyGrid rasterize(const WorldMap& world, double inflation_m) {
  OccupancyGrid grid(world.bounds, world.resolution_m);
  grid.addObstacles(world.obstacles, inflation_m);
  return grid;
}

}  // namespace swarmplan::map
