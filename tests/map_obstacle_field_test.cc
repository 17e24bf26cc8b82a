#include "swarmplan/map/obstacle_field.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "swarmplan/common/rng.h"
#include "swarmplan/map/esdf.h"
#include "swarmplan/map/occupancy_grid.h"

namespace swarmplan::map {
namespace {

std::vector<Obstacle> someObstacles() {
  std::vector<Obstacle> obs;
  obs.push_back(Box{Vec3(-2.0, -1.0, 0.0), Vec3(-1.2, 0.3, 2.0)});
  obs.push_back(Box{Vec3(1.05, 1.05, 0.0), Vec3(1.55, 1.45, 2.0)});
  obs.push_back(Cylinder{Vec2(0.3, -1.7), 0.37, 0.0, 2.0});
  obs.push_back(Cylinder{Vec2(3.9, 2.9), 0.5, 0.0, 1.0});  // crosses the bounds
  return obs;
}

Bounds someBounds() { return Bounds{Vec3(-4.0, -3.0, 0.0), Vec3(4.0, 3.0, 2.0)}; }

TEST(ObstacleField, EqualsBruteForceDistanceCappedEverywhere) {
  const auto obs = someObstacles();
  const ObstacleField field(obs, someBounds(), 0.8, 0.5);
  Rng rng(3);
  for (int i = 0; i < 20000; ++i) {
    // Also outside the bounds, where the field answers by brute force.
    const Vec3 p(rng.uniform(-5.0, 5.0), rng.uniform(-4.0, 4.0), rng.uniform(-0.5, 2.5));
    const double expected = std::min(0.8, signedDistance(obs, p));
    ASSERT_NEAR(field.distance(p), expected, 1e-12) << p.transpose();
  }
}

TEST(ObstacleField, GradientPointsAwayFromTheNearestSurface) {
  const ObstacleField field(someObstacles(), someBounds());
  Vec3 g;
  // 0.1 m east of the first box's east face: distance 0.1, gradient +x.
  EXPECT_NEAR(field.distanceAndGradient(Vec3(-1.1, -0.5, 1.0), &g), 0.1, 1e-12);
  EXPECT_NEAR(g.x(), 1.0, 1e-6);
  EXPECT_NEAR(g.y(), 0.0, 1e-6);
  // Beyond the cap the field is flat.
  EXPECT_DOUBLE_EQ(field.distanceAndGradient(Vec3(3.0, -2.5, 1.0), &g), 1.0);
  EXPECT_NEAR(g.norm(), 0.0, 1e-12);
}

// The reason the field exists: near a corner the voxel ESDF (distances between voxel centres)
// overestimates the clearance (here by more than 0.2 m at 0.2 m resolution: half a voxel diagonal
// from rasterizing by voxel centres, more from interpolating between them); the exact field
// does not.
TEST(ObstacleField, VoxelEsdfOverestimatesNearCornersTheExactFieldDoesNot) {
  WorldMap world;
  world.bounds = someBounds();
  world.resolution_m = 0.2;
  world.obstacles = someObstacles();
  const Esdf esdf(rasterize(world, 0.0));
  const ObstacleField exact(world.obstacles, world.bounds, 2.0);
  double worst_overestimate = 0.0;
  Rng rng(5);
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p(rng.uniform(-3.5, 3.5), rng.uniform(-2.5, 2.5), rng.uniform(0.5, 1.5));
    const double truth = signedDistance(world.obstacles, p);
    if (truth < 0.0 || truth > 1.0) continue;
    EXPECT_NEAR(exact.distance(p), truth, 1e-12);
    worst_overestimate = std::max(worst_overestimate, esdf.distance(p) - truth);
  }
  EXPECT_GT(worst_overestimate, 0.05);  // the defect the exact CHECK removes
  EXPECT_LT(worst_overestimate, 0.2 * std::sqrt(3.0));
}

}  // namespace
}  // namespace swarmplan::map
