#include "swarmplan/map/obstacles.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmplan::map {
namespace {

// Signed distance of a point whose per-axis offsets from an axis-aligned slab are q (positive
// outside the slab along that axis): exact for boxes in any dimension.
template <typename V>
double slabSignedDistance(const V& q) {
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

}  // namespace

double signedDistance(const Obstacle& obstacle, const Vec3& p) {
  if (const auto* box = std::get_if<Box>(&obstacle)) {
    const Vec3 center = 0.5 * (box->min + box->max);
    const Vec3 half = 0.5 * (box->max - box->min);
    return slabSignedDistance(Vec3((p - center).cwiseAbs() - half));
  }
  const auto& cyl = std::get<Cylinder>(obstacle);
  // Radial and vertical offsets combine like a 2-D box in (r, z).
  const double radial = (p.head<2>() - cyl.center).norm() - cyl.radius_m;
  const double z_center = 0.5 * (cyl.z_min_m + cyl.z_max_m);
  const double vertical = std::abs(p.z() - z_center) - 0.5 * (cyl.z_max_m - cyl.z_min_m);
  return slabSignedDistance(Vec2(radial, vertical));
}

double signedDistance(const std::vector<Obstacle>& obstacles, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& o : obstacles) best = std::min(best, signedDistance(o, p));
  return best;
}

Box boundingBox(const Obstacle& obstacle) {
  if (const auto* box = std::get_if<Box>(&obstacle)) return *box;
  const auto& cyl = std::get<Cylinder>(obstacle);
  Box b;
  b.min << cyl.center.x() - cyl.radius_m, cyl.center.y() - cyl.radius_m, cyl.z_min_m;
  b.max << cyl.center.x() + cyl.radius_m, cyl.center.y() + cyl.radius_m, cyl.z_max_m;
  return b;
}

}  // namespace swarmplan::map
