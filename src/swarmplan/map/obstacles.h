// Obstacle shapes of the world model and their exact geometry.
#pragma once

#include <algorithm>
#include <variant>
#include <vector>

#include "swarmplan/common/types.h"

namespace swarmplan::map {

/// Axis-aligned box [min, max] in metres.
struct Box {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
};

/// Vertical cylinder: disc of `radius_m` around `center` (x, y), from z_min_m to z_max_m.
struct Cylinder {
  Vec2 center = Vec2::Zero();
  double radius_m = 0.0;
  double z_min_m = 0.0;
  double z_max_m = 0.0;
};

using Obstacle = std::variant<Box, Cylinder>;

/// Axis-aligned bounds of the world in metres.
struct Bounds {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();

  [[nodiscard]] bool contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  [[nodiscard]] Vec3 size() const { return max - min; }
  /// How far p lies outside (the largest excess over the axes; 0 inside).
  [[nodiscard]] double outside(const Vec3& p) const {
    return std::max({0.0, (min - p).maxCoeff(), (p - max).maxCoeff()});
  }
};

/// The ground-truth world: bounds, grid resolution and obstacle shapes.
struct WorldMap {
  Bounds bounds;
  double resolution_m = 0.2;
  std::vector<Obstacle> obstacles;
};

/// Exact signed distance from p to the obstacle surface (negative inside), metres.
double signedDistance(const Obstacle& obstacle, const Vec3& p);
/// Smallest signed distance from p to any obstacle (+infinity when there are none).
double signedDistance(const std::vector<Obstacle>& obstacles, const Vec3& p);
/// Axis-aligned bounding box of an obstacle.
Box boundingBox(const Obstacle& obstacle);

}  // namespace swarmplan::map
