#include "swarmplan/frontend/astar.h"

#include <gtest/gtest.h>

#include "frontend_test_util.h"
#include "swarmplan/frontend/path_utils.h"

namespace swarmplan::frontend {
namespace {

using testing::box;
using testing::TestWorld;
using testing::validPath;

// A wall across x = 0 from y = -5 to y = 3 (gap 3..5), full height.
TestWorld wallWorld() {
  return TestWorld({Vec3(-5, -5, 0), Vec3(5, 5, 1)}, 0.1,
                   {box(Vec3(-0.1, -5, 0), Vec3(0.1, 3, 1))});
}

TEST(AStar, GoesAroundAWallNearlyOptimally) {
  const TestWorld w = wallWorld();
  const Vec3 s(-2, 0, 0.5), g(2, 0, 0.5);
  const AStarResult r = AStar().search(s, g, w.inflated);
  ASSERT_EQ(r.status, AStarStatus::kSuccess) << r.reason;
  EXPECT_TRUE(validPath(r.path, s, g, w.inflated));
  // Optimum: via the inflated wall end (|x| <= 0.3, y >= 3.2): 2 * |(2, 3.2)| = 7.55 m.
  const double optimum = 2.0 * Vec2(2.0, 3.2).norm();
  EXPECT_GT(pathLength(r.path), optimum - 0.05);
  EXPECT_LT(pathLength(r.path), optimum + 0.5);
  EXPECT_LT(r.path.size(), 8u);  // simplified
  EXPECT_FALSE(r.start_snapped);
  EXPECT_FALSE(r.goal_snapped);
}

TEST(AStar, UnsimplifiedPathIsVoxelCentres) {
  const TestWorld w = wallWorld();
  AStarOptions o;
  o.simplify = false;
  const Vec3 s(-2, 0, 0.5), g(2, 0, 0.5);
  const AStarResult r = AStar(o).search(s, g, w.inflated);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(validPath(r.path, s, g, w.inflated));
  EXPECT_GT(r.path.size(), 40u);
  EXPECT_NEAR(pathLength(r.path), r.grid_cost_m, 0.3);
}

TEST(AStar, EnclosedGoalIsNoPath) {
  const TestWorld w({Vec3(-3, -3, 0), Vec3(3, 3, 1)}, 0.2,
                    {box(Vec3(1, -1, 0), Vec3(2.4, -0.8, 1)), box(Vec3(1, 0.8, 0), Vec3(2.4, 1, 1)),
                     box(Vec3(1, -1, 0), Vec3(1.2, 1, 1)), box(Vec3(2.2, -1, 0), Vec3(2.4, 1, 1))});
  const AStarResult r = AStar().search(Vec3(-2, 0, 0.5), Vec3(1.7, 0, 0.5), w.inflated);
  EXPECT_EQ(r.status, AStarStatus::kNoPath);
  EXPECT_TRUE(r.path.empty());
  EXPECT_GT(r.expansions, 100);
}

TEST(AStar, AFailedSearchIsAnsweredFromTheCacheUntilTheGridChanges) {
  TestWorld w({Vec3(-3, -3, 0), Vec3(3, 3, 1)}, 0.2,
              {box(Vec3(1, -1, 0), Vec3(2.4, -0.8, 1)), box(Vec3(1, 0.8, 0), Vec3(2.4, 1, 1)),
               box(Vec3(1, -1, 0), Vec3(1.2, 1, 1)), box(Vec3(2.2, -1, 0), Vec3(2.4, 1, 1))});
  const AStar astar;
  const Vec3 goal(1.7, 0, 0.5);
  const AStarResult first = astar.search(Vec3(-2, 0, 0.5), goal, w.inflated);
  ASSERT_EQ(first.status, AStarStatus::kNoPath);
  EXPECT_EQ(astar.cachedFailures(), 0);
  // The same voxels (the start 3 cm off, as a hovering drone's): the same answer, not searched.
  const AStarResult again = astar.search(Vec3(-1.97, 0.02, 0.5), goal, w.inflated);
  EXPECT_EQ(astar.cachedFailures(), 1);
  EXPECT_EQ(again.status, first.status);
  EXPECT_EQ(again.expansions, first.expansions);
  EXPECT_EQ(again.reason, first.reason);
  // A copy of the grid has the same contents: still the cache.
  const map::OccupancyGrid copy = w.inflated;
  (void)astar.search(Vec3(-2, 0, 0.5), goal, copy);
  EXPECT_EQ(astar.cachedFailures(), 2);
  // Another start voxel is searched.
  (void)astar.search(Vec3(-1, 0, 0.5), goal, w.inflated);
  EXPECT_EQ(astar.cachedFailures(), 2);
  // Open the pocket (its west wall, voxels x = 1.0 .. 1.4 at y = 0): searched again, and found.
  const std::uint64_t before = w.inflated.revision();
  for (double x = 0.7; x <= 1.5; x += 0.2) {
    for (double z = 0.1; z < 1.0; z += 0.2) w.inflated.set(w.inflated.toIndex(Vec3(x, 0.1, z)), false);
  }
  EXPECT_NE(w.inflated.revision(), before);
  const AStarResult open = astar.search(Vec3(-2, 0, 0.5), goal, w.inflated);
  EXPECT_EQ(astar.cachedFailures(), 2);
  EXPECT_EQ(open.status, AStarStatus::kSuccess) << open.reason;
  // Setting a voxel to what it was does not change the contents.
  const std::uint64_t same = w.inflated.revision();
  w.inflated.set(w.inflated.toIndex(Vec3(0.7, 0.1, 0.1)), false);
  EXPECT_EQ(w.inflated.revision(), same);
}

TEST(AStar, RespectsTheExpansionCap) {
  const TestWorld w = wallWorld();
  AStarOptions o;
  o.max_expansions = 50;
  const AStarResult r = AStar(o).search(Vec3(-2, 0, 0.5), Vec3(2, 0, 0.5), w.inflated);
  EXPECT_EQ(r.status, AStarStatus::kExpansionLimit);
  EXPECT_LE(r.expansions, 50);
  EXPECT_TRUE(r.path.empty());
}

TEST(AStar, SnapsAnOccupiedStartNearFreeSpace) {
  const TestWorld w = wallWorld();
  // Voxel centred at x = -0.25 is 0.15 m from the wall: occupied once inflated by 0.2 m; the
  // voxel at x = -0.35 next to it is free.
  const Vec3 s(-0.25, 0, 0.55), g(2, 0, 0.5);
  ASSERT_TRUE(w.inflated.occupiedAt(s));
  const AStarResult r = AStar().search(s, g, w.inflated);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_TRUE(r.start_snapped);
  EXPECT_FALSE(w.inflated.occupiedAt(r.path.front()));
  EXPECT_LT((r.path.front() - s).norm(), 0.25);
  EXPECT_EQ(r.path.back(), g);
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    EXPECT_TRUE(map::lineOfSight(w.inflated, r.path[i - 1], r.path[i]));
  }
  AStarOptions no_snap;
  no_snap.snap_radius_voxels = 0;
  EXPECT_EQ(AStar(no_snap).search(s, g, w.inflated).status, AStarStatus::kStartInCollision);
}

TEST(AStar, DeepInsideAnObstacleOrOutside) {
  const TestWorld w({Vec3(-5, -5, 0), Vec3(5, 5, 1)}, 0.1, {box(Vec3(-1, -1, 0), Vec3(1, 1, 1))});
  const AStar astar;
  EXPECT_EQ(astar.search(Vec3(0, 0, 0.5), Vec3(3, 0, 0.5), w.inflated).status,
            AStarStatus::kStartInCollision);
  EXPECT_EQ(astar.search(Vec3(3, 0, 0.5), Vec3(0, 0, 0.5), w.inflated).status,
            AStarStatus::kGoalInCollision);
  EXPECT_EQ(astar.search(Vec3(9, 0, 0.5), Vec3(3, 0, 0.5), w.inflated).status,
            AStarStatus::kStartOutsideMap);
  EXPECT_EQ(astar.search(Vec3(3, 0, 0.5), Vec3(3, 0, -1), w.inflated).status,
            AStarStatus::kGoalOutsideMap);
  const AStarResult same = astar.search(Vec3(3, 0, 0.5), Vec3(3.01, 0, 0.5), w.inflated);
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same.path.size(), 2u);
}

}  // namespace
}  // namespace swarmplan::frontend
