// Analytic distance fields for optimizer tests (no grid ESDF needed).
#pragma once

#include <limits>
#include <vector>

#include "swarmplan/map/distance_field.h"

namespace swarmplan::testing {

/// Union of spheres: distance to the nearest sphere surface (negative inside).
class SpheresField : public map::DistanceField {
 public:
  struct Sphere {
    Vec3 center;
    double radius_m;
  };
  explicit SpheresField(std::vector<Sphere> spheres) : spheres_(std::move(spheres)) {}

  [[nodiscard]] double distance(const Vec3& p) const override {
    Vec3 g;
    return distanceAndGradient(p, &g);
  }
  double distanceAndGradient(const Vec3& p, Vec3* grad) const override {
    double best = std::numeric_limits<double>::infinity();
    *grad = Vec3::UnitX();
    for (const Sphere& s : spheres_) {
      const Vec3 r = p - s.center;
      const double n = r.norm();
      const double d = n - s.radius_m;
      if (d < best) {
        best = d;
        *grad = n > 1e-12 ? Vec3(r / n) : Vec3::UnitX();
      }
    }
    return best;
  }

 private:
  std::vector<Sphere> spheres_;
};

/// Half-space below the plane n·p = offset is the obstacle: distance n·p - offset.
class PlaneField : public map::DistanceField {
 public:
  PlaneField(const Vec3& normal, double offset) : n_(normal.normalized()), offset_(offset) {}
  [[nodiscard]] double distance(const Vec3& p) const override { return n_.dot(p) - offset_; }
  double distanceAndGradient(const Vec3& p, Vec3* grad) const override {
    *grad = n_;
    return distance(p);
  }

 private:
  Vec3 n_;
  double offset_;
};

}  // namespace swarmplan::testing
