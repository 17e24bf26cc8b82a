// Shared fixtures of the front-end tests: small worlds, an analytic distance field and checks.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "swarmplan/common/types.h"
#include "swarmplan/map/distance_field.h"
#include "swarmplan/map/obstacles.h"
#include "swarmplan/map/occupancy_grid.h"
#include "swarmplan/map/raycast.h"

namespace swarmplan::frontend::testing {

constexpr double kDroneRadius = 0.2;

/// Exact distance to a list of obstacles (gradient by central differences).
class ObstacleField final : public map::DistanceField {
 public:
  explicit ObstacleField(std::vector<map::Obstacle> obstacles) : obstacles_(std::move(obstacles)) {}
  [[nodiscard]] double distance(const Vec3& p) const override {
    return obstacles_.empty() ? 1e9 : map::signedDistance(obstacles_, p);
  }
  double distanceAndGradient(const Vec3& p, Vec3* grad) const override {
    constexpr double h = 1e-5;
    for (int a = 0; a < 3; ++a) {
      Vec3 d = Vec3::Zero();
      d[a] = h;
      (*grad)[a] = (distance(p + d) - distance(p - d)) / (2 * h);
    }
    return distance(p);
  }

 private:
  std::vector<map::Obstacle> obstacles_;
};

/// A world, its grid inflated by the drone radius and an exact field.
struct TestWorld {
  map::WorldMap world;
  map::OccupancyGrid inflated;
  ObstacleField field;

  TestWorld(const map::Bounds& bounds, double resolution, std::vector<map::Obstacle> obstacles)
      : world{bounds, resolution, obstacles},
        inflated(map::rasterize(world, kDroneRadius)),
        field(std::move(obstacles)) {}
};

inline map::Box box(const Vec3& lo, const Vec3& hi) { return map::Box{lo, hi}; }
inline map::Cylinder pillar(double x, double y, double r, double z0, double z1) {
  return map::Cylinder{Vec2(x, y), r, z0, z1};
}

/// Every segment visible on the grid, and the path runs from start to goal exactly.
inline ::testing::AssertionResult validPath(const Path& path, const Vec3& start, const Vec3& goal,
                                            const map::OccupancyGrid& grid) {
  if (path.size() < 2)
    return ::testing::AssertionFailure() << "path has " << path.size() << " points";
  if (path.front() != start) return ::testing::AssertionFailure() << "path does not begin at start";
  if (path.back() != goal) return ::testing::AssertionFailure() << "path does not end at goal";
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (!map::lineOfSight(grid, path[i - 1], path[i])) {
      return ::testing::AssertionFailure()
             << "segment " << i - 1 << " (" << path[i - 1].transpose() << ") -> ("
             << path[i].transpose() << ") is in collision";
    }
  }
  return ::testing::AssertionSuccess();
}

/// True when SWARMPLAN_TEST_SCALE=small (sanitizer builds shrink heavy tests).
inline bool smallScale() {
  const char* s = std::getenv("SWARMPLAN_TEST_SCALE");
  return s != nullptr && std::string(s) == "small";
}

}  // namespace swarmplan::frontend::testing
