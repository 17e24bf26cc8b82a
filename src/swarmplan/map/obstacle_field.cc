#include "swarmplan/map/obstacle_field.h"

#include <algorithm>
#include <cmath>

#include "swarmplan/common/check.h"

namespace swarmplan::map {

ObstacleField::ObstacleField(std::vector<Obstacle> obstacles, const Bounds& bounds, double cap_m,
                             double cell_m)
    : obstacles_(std::move(obstacles)), bounds_(bounds), cap_m_(cap_m), cell_m_(cell_m) {
  SP_CHECK(cap_m > 0.0 && cell_m > 0.0, "cap ({}) and cell ({}) must be positive", cap_m, cell_m);
  const Vec3 size = bounds_.size();
  nx_ = std::max(1, static_cast<int>(std::ceil(size.x() / cell_m_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(size.y() / cell_m_)));
  cells_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), {});
  for (std::size_t k = 0; k < obstacles_.size(); ++k) {
    // Every point within cap_m of the obstacle lies in its footprint grown by cap_m.
    const Box b = boundingBox(obstacles_[k]);
    const auto cellIndex = [&](double v, double lo, int n) {
      return std::clamp(static_cast<int>(std::floor((v - lo) / cell_m_)), 0, n - 1);
    };
    const int x0 = cellIndex(b.min.x() - cap_m_, bounds_.min.x(), nx_);
    const int x1 = cellIndex(b.max.x() + cap_m_, bounds_.min.x(), nx_);
    const int y0 = cellIndex(b.min.y() - cap_m_, bounds_.min.y(), ny_);
    const int y1 = cellIndex(b.max.y() + cap_m_, bounds_.min.y(), ny_);
    for (int ix = x0; ix <= x1; ++ix) {
      for (int iy = y0; iy <= y1; ++iy) {
        cells_[static_cast<std::size_t>(iy) * nx_ + ix].push_back(static_cast<int>(k));
      }
    }
  }
}

double ObstacleField::distance(const Vec3& p) const {
  const double fx = (p.x() - bounds_.min.x()) / cell_m_;
  const double fy = (p.y() - bounds_.min.y()) / cell_m_;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < nx_ && fy < ny_)) {
    return std::min(cap_m_, signedDistance(obstacles_, p));
  }
  const auto& cell = cells_[static_cast<std::size_t>(fy) * nx_ + static_cast<std::size_t>(fx)];
  double d = cap_m_;
  for (const int k : cell) d = std::min(d, signedDistance(obstacles_[k], p));
  return d;
}

double ObstacleField::distanceAndGradient(const Vec3& p, Vec3* grad) const {
  constexpr double kStep = 1e-4;
  for (int a = 0; a < 3; ++a) {
    Vec3 hi = p;
    Vec3 lo = p;
    hi[a] += kStep;
    lo[a] -= kStep;
    (*grad)[a] = (distance(hi) - distance(lo)) / (2.0 * kStep);
  }
  return distance(p);
}

}  // namespace swarmplan::map
