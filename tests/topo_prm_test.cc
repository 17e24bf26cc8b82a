#include "swarmplan/frontend/topo_prm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "frontend_test_util.h"
#include "swarmplan/common/check.h"
#include "swarmplan/common/rng.h"
#include "swarmplan/frontend/path_utils.h"
#include "swarmplan/frontend/uvd.h"
#include "swarmplan/frontend/visibility.h"
#include "swarmplan/map/raycast.h"

namespace swarmplan::frontend {
namespace {

using testing::box;
using testing::pillar;
using testing::TestWorld;
using testing::validPath;

double maxY(const Path& p) {
  double y = -1e9;
  for (const Vec3& q : p) y = std::max(y, q.y());
  return y;
}
double minY(const Path& p) {
  double y = 1e9;
  for (const Vec3& q : p) y = std::min(y, q.y());
  return y;
}

// One 1 x 2 m box, full height, between start (-3, 0) and goal (3, 0).
TestWorld oneBoxWorld() {
  return TestWorld({Vec3(-5, -5, 0), Vec3(5, 5, 2)}, 0.1,
                   {box(Vec3(-0.5, -1, 0), Vec3(0.5, 1, 2))});
}

TEST(Uvd, LeftAndRightOfABoxAreNotEquivalentTwoLeftDetoursAre) {
  const TestWorld w = oneBoxWorld();
  const Vec3 s(-3, 0, 1), g(3, 0, 1);
  const Path left = {s, Vec3(0, 2, 1), g};
  const Path left_wide = {s, Vec3(-1, 3, 1.2), Vec3(1, 2.5, 0.8), g};
  const Path right = {s, Vec3(0, -2, 1), g};
  for (const Path* p : {&left, &left_wide, &right}) ASSERT_TRUE(validPath(*p, s, g, w.inflated));
  EXPECT_FALSE(uvdEquivalent(left, right, w.inflated));
  EXPECT_FALSE(uvdEquivalent(right, left_wide, w.inflated));
  EXPECT_TRUE(uvdEquivalent(left, left_wide, w.inflated));
  EXPECT_TRUE(uvdEquivalent(left_wide, left, w.inflated));
  EXPECT_TRUE(uvdEquivalent(right, right, w.inflated));
}

TEST(Uvd, CoarseResamplingCapStillSeesTheObstacle) {
  const TestWorld w = oneBoxWorld();
  const Vec3 s(-3, 0, 1), g(3, 0, 1);
  UvdOptions o;
  o.max_points = 3;  // start, middle, goal
  EXPECT_FALSE(uvdEquivalent(Path{s, Vec3(0, 2, 1), g}, Path{s, Vec3(0, -2, 1), g}, w.inflated, o));
}

// The planners' visibility walk must answer exactly as map::lineOfSight (the tests and the final
// verification use the latter): random segments, axis-aligned ones and ones on voxel faces.
TEST(Visibility, AgreesWithMapLineOfSight) {
  std::vector<map::Obstacle> obstacles;
  Rng rng(5);
  for (int i = 0; i < 30; ++i) {
    const Vec3 c(rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(0, 2));
    obstacles.push_back(box(c, c + Vec3(rng.uniform(0.1, 1), rng.uniform(0.1, 1), 1)));
  }
  const TestWorld w({Vec3(-5, -5, 0), Vec3(5, 5, 2)}, 0.2, obstacles);
  const VisibilityChecker vis(w.inflated);
  int visible = 0;
  auto randomPoint = [&](bool snapped) {
    Vec3 p(rng.uniform(-5.5, 5.5), rng.uniform(-5.5, 5.5), rng.uniform(-0.5, 2.5));
    if (snapped) p = (p / 0.2).array().round().matrix() * 0.2;  // on voxel faces and corners
    return p;
  };
  for (int i = 0; i < 20000; ++i) {
    const Vec3 a = randomPoint(i % 3 == 0);
    Vec3 b = randomPoint(i % 3 == 0);
    if (i % 5 == 1) b = Vec3(b.x(), a.y(), a.z());  // axis-aligned
    const bool expected = map::lineOfSight(w.inflated, a, b);
    ASSERT_EQ(vis.visible(a, b), expected) << a.transpose() << " -> " << b.transpose();
    visible += expected;
  }
  EXPECT_GT(visible, 1000);
  EXPECT_FALSE(vis.visible(Vec3(std::nan(""), 0, 1), Vec3(0, 0, 1)));
}

TEST(PathUtils, ResampleAndLength) {
  const Path p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 2, 0)};
  EXPECT_DOUBLE_EQ(pathLength(p), 3.0);
  const Path r = resampleByArcLength(p, 4);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_TRUE(r[1].isApprox(Vec3(1, 0, 0)));
  EXPECT_TRUE(r[2].isApprox(Vec3(1, 1, 0)));
  EXPECT_EQ(r[3], p.back());
  EXPECT_THROW(resampleByArcLength({}, 3), UsageError);
}

TEST(PathUtils, ShortcutKeepsVisibilityAndShortens) {
  const TestWorld w = oneBoxWorld();
  const Vec3 s(-3, 0, 1), g(3, 0, 1);
  const Path zigzag = {s, Vec3(-2, 2, 1), Vec3(-1, 3, 1), Vec3(0, 2, 1), Vec3(1, 3, 1), g};
  ASSERT_TRUE(validPath(zigzag, s, g, w.inflated));
  const VisibilityChecker vis(w.inflated);
  const Path sc = shortcutPath(zigzag, vis, &w.field);
  EXPECT_TRUE(validPath(sc, s, g, w.inflated));
  EXPECT_LT(pathLength(sc), pathLength(zigzag) - 0.5);
  EXPECT_LT(sc.size(), zigzag.size());
  for (std::size_t i = 1; i + 1 < sc.size(); ++i) EXPECT_GT(sc[i].y(), 1.0);  // still left
}

TEST(TopoPrm, SinglePillarGivesBothSides) {
  const TestWorld w({Vec3(-8, -5, 0), Vec3(8, 5, 2)}, 0.1, {pillar(0, 0, 0.6, 0, 2)});
  const Vec3 s(-5, 0, 1), g(5, 0, 1);
  const TopoResult r = TopoPrm().search(s, g, w.inflated, w.field, 7);
  ASSERT_EQ(r.status, TopoStatus::kSuccess) << r.reason;
  ASSERT_GE(r.paths.size(), 2u);
  bool left = false, right = false;
  for (const Path& p : r.paths) {
    EXPECT_TRUE(validPath(p, s, g, w.inflated));
    left |= maxY(p) > 0.6;
    right |= minY(p) < -0.6;
  }
  EXPECT_TRUE(left);
  EXPECT_TRUE(right);
  for (std::size_t i = 1; i < r.paths.size(); ++i) {
    EXPECT_LE(pathLength(r.paths[i - 1]), pathLength(r.paths[i]));
    EXPECT_FALSE(uvdEquivalent(r.paths[0], r.paths[i], w.inflated));
  }
  EXPECT_LE(r.stats.samples_drawn, TopoPrmOptions{}.max_samples);
  EXPECT_GE(r.stats.guards, 2);
  EXPECT_GE(r.stats.connectors, 2);
  EXPECT_EQ(r.stats.paths_returned, static_cast<int>(r.paths.size()));
  EXPECT_EQ(r.graph.positions.size(), r.graph.kinds.size());
  EXPECT_EQ(r.stats.nodes_after_pruning, static_cast<int>(r.graph.positions.size()));
}

TEST(TopoPrm, SeveralPillarsGiveSeveralClasses) {
  const TestWorld w(
      {Vec3(-8, -5, 0), Vec3(8, 5, 2)}, 0.1,
      {pillar(-2, 0, 0.5, 0, 2), pillar(1, 1.2, 0.5, 0, 2), pillar(1, -1.2, 0.5, 0, 2)});
  const Vec3 s(-5, 0, 1), g(5, 0, 1);
  const TopoResult r = TopoPrm().search(s, g, w.inflated, w.field, 3);
  ASSERT_EQ(r.status, TopoStatus::kSuccess) << r.reason;
  EXPECT_GE(r.paths.size(), 3u);
  for (const Path& p : r.paths) EXPECT_TRUE(validPath(p, s, g, w.inflated));
  for (std::size_t i = 0; i < r.paths.size(); ++i) {
    for (std::size_t j = i + 1; j < r.paths.size(); ++j) {
      EXPECT_FALSE(uvdEquivalent(r.paths[i], r.paths[j], w.inflated)) << i << " vs " << j;
    }
  }
}

TEST(TopoPrm, SameSeedSamePaths) {
  const TestWorld w({Vec3(-8, -5, 0), Vec3(8, 5, 2)}, 0.1,
                    {pillar(-2, 0, 0.5, 0, 2), pillar(1, 1.2, 0.5, 0, 2)});
  const Vec3 s(-5, 0.3, 1), g(5, -0.2, 1);
  const TopoPrm prm;
  const TopoResult a = prm.search(s, g, w.inflated, w.field, 42);
  const TopoResult b = prm.search(s, g, w.inflated, w.field, 42);
  ASSERT_EQ(a.status, TopoStatus::kSuccess);
  ASSERT_EQ(a.paths.size(), b.paths.size());
  for (std::size_t i = 0; i < a.paths.size(); ++i) EXPECT_EQ(a.paths[i], b.paths[i]);
  EXPECT_EQ(a.stats.guards, b.stats.guards);
  EXPECT_EQ(a.stats.connectors, b.stats.connectors);
  EXPECT_EQ(a.graph.positions, b.graph.positions);
}

TEST(TopoPrm, DirectLineIsOneOfThePathsWhenVisible) {
  const TestWorld w({Vec3(-8, -5, 0), Vec3(8, 5, 2)}, 0.1, {pillar(0, 2, 0.5, 0, 2)});
  const Vec3 s(-5, 0, 1), g(5, 0, 1);
  const TopoResult r = TopoPrm().search(s, g, w.inflated, w.field, 1);
  ASSERT_EQ(r.status, TopoStatus::kSuccess) << r.reason;
  EXPECT_EQ(r.paths.front(), (Path{s, g}));
  EXPECT_GE(r.paths.size(), 2u) << r.reason << " guards " << r.stats.guards << " connectors "
                                << r.stats.connectors << " nodes " << r.stats.nodes_after_pruning
                                << " short " << r.stats.short_paths;  // and the far side
}

TEST(TopoPrm, StartEqualsGoal) {
  const TestWorld w = oneBoxWorld();
  const Vec3 s(-3, 0, 1);
  const TopoResult r = TopoPrm().search(s, s, w.inflated, w.field, 1);
  EXPECT_EQ(r.status, TopoStatus::kStartEqualsGoal);
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.paths.size(), 1u);
  EXPECT_EQ(r.paths[0], (Path{s, s}));
  EXPECT_FALSE(r.reason.empty());
}

TEST(TopoPrm, GoalStraightAboveStart) {
  // A slab between start and goal: the paths must go around it; the sampling frame is built with
  // a vertical along-axis.
  const TestWorld w({Vec3(-5, -5, 0), Vec3(5, 5, 4)}, 0.1,
                    {box(Vec3(-1, -1, 1.8), Vec3(1, 1, 2.2))});
  const Vec3 s(0, 0, 0.8), g(0, 0, 3.2);
  const TopoResult r = TopoPrm().search(s, g, w.inflated, w.field, 5);
  ASSERT_EQ(r.status, TopoStatus::kSuccess) << r.reason;
  for (const Path& p : r.paths) {
    EXPECT_TRUE(validPath(p, s, g, w.inflated));
    for (const Vec3& q : p) EXPECT_TRUE(q.allFinite());
  }
  // Unobstructed vertical: the straight line.
  const TestWorld open({Vec3(-5, -5, 0), Vec3(5, 5, 4)}, 0.1, {});
  const TopoResult o = TopoPrm().search(s, g, open.inflated, open.field, 5);
  ASSERT_EQ(o.status, TopoStatus::kSuccess) << o.reason;
  EXPECT_EQ(o.paths.front(), (Path{s, g}));
}

TEST(TopoPrm, EndPointsInCollisionOrOutside) {
  const TestWorld w = oneBoxWorld();
  const TopoPrm prm;
  const Vec3 free_point(-3, 0, 1), in_box(0, 0, 1);
  EXPECT_EQ(prm.search(in_box, free_point, w.inflated, w.field, 1).status,
            TopoStatus::kStartInCollision);
  EXPECT_EQ(prm.search(free_point, in_box, w.inflated, w.field, 1).status,
            TopoStatus::kGoalInCollision);
  // Within the drone radius of the box surface (free in the world, occupied once inflated).
  EXPECT_EQ(prm.search(Vec3(-0.6, 0, 1), free_point, w.inflated, w.field, 1).status,
            TopoStatus::kStartInCollision);
  EXPECT_EQ(prm.search(Vec3(-30, 0, 1), free_point, w.inflated, w.field, 1).status,
            TopoStatus::kStartOutsideMap);
  EXPECT_EQ(prm.search(free_point, Vec3(0, 0, 9), w.inflated, w.field, 1).status,
            TopoStatus::kGoalOutsideMap);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(prm.search(Vec3(nan, 0, 1), free_point, w.inflated, w.field, 1).status,
            TopoStatus::kStartOutsideMap);
}

TEST(TopoPrm, EnclosedGoalHasNoPath) {
  // Goal inside a closed hollow box (walls 0.2 m thick).
  std::vector<map::Obstacle> walls = {
      box(Vec3(1, -1, 0), Vec3(3, -0.8, 2)), box(Vec3(1, 0.8, 0), Vec3(3, 1, 2)),
      box(Vec3(1, -1, 0), Vec3(1.2, 1, 2)), box(Vec3(2.8, -1, 0), Vec3(3, 1, 2))};
  const TestWorld w({Vec3(-5, -5, 0), Vec3(5, 5, 2)}, 0.1, walls);
  const TopoResult r = TopoPrm().search(Vec3(-3, 0, 1), Vec3(2, 0, 1), w.inflated, w.field, 1);
  EXPECT_EQ(r.status, TopoStatus::kNoPath);
  EXPECT_TRUE(r.paths.empty());
  EXPECT_FALSE(r.reason.empty());
}

TEST(TopoPrm, HugeMapIsBoundedBySamples) {
  // 400 x 400 x 20 m at 1 m: the box is clipped to the bounds and work is bounded by max_samples.
  std::vector<map::Obstacle> obstacles;
  for (int i = 0; i < 20; ++i)
    obstacles.push_back(pillar(-150 + 15 * i, (i % 3 - 1) * 1.5, 1.0, 0, 20));
  const TestWorld w({Vec3(-200, -200, 0), Vec3(200, 200, 20)}, 1.0, obstacles);
  TopoPrmOptions o;
  o.max_samples = 1000;
  o.max_idle_samples = 0;  // draw exactly max_samples
  const Vec3 s(-190, 0, 1), g(190, 0, 19);
  const TopoResult r = TopoPrm(o).search(s, g, w.inflated, w.field, 9);
  EXPECT_EQ(r.stats.samples_drawn, 1000);
  EXPECT_FALSE(r.stats.converged);
  EXPECT_LE(static_cast<int>(r.graph.positions.size()), 1002);
  ASSERT_EQ(r.status, TopoStatus::kSuccess) << r.reason;
  for (const Path& p : r.paths) EXPECT_TRUE(validPath(p, s, g, w.inflated));

  // Default options: the idle-sample rule ends the sampling before max_samples.
  const TopoResult d = TopoPrm().search(s, g, w.inflated, w.field, 9);
  EXPECT_TRUE(d.stats.converged);
  EXPECT_LT(d.stats.samples_drawn, TopoPrmOptions{}.max_samples);
  ASSERT_EQ(d.status, TopoStatus::kSuccess) << d.reason;
  for (const Path& p : d.paths) EXPECT_TRUE(validPath(p, s, g, w.inflated));
}

TEST(TopoPrm, InvalidOptionsThrow) {
  TopoPrmOptions o;
  o.max_paths = 0;
  EXPECT_THROW(TopoPrm{o}, UsageError);
  o = {};
  o.max_length_ratio = 0.5;
  EXPECT_THROW(TopoPrm{o}, UsageError);
}

TEST(TopoPrm, DfsCapsBoundThePathEnumeration) {
  const TestWorld w(
      {Vec3(-8, -5, 0), Vec3(8, 5, 2)}, 0.1,
      {pillar(-2, 0, 0.5, 0, 2), pillar(1, 1.2, 0.5, 0, 2), pillar(1, -1.2, 0.5, 0, 2)});
  TopoPrmOptions o;
  o.max_dfs_expansions = 5;
  const TopoResult r = TopoPrm(o).search(Vec3(-5, 0, 1), Vec3(5, 0, 1), w.inflated, w.field, 3);
  EXPECT_LE(r.stats.dfs_expansions, 5);
  EXPECT_TRUE(r.stats.dfs_truncated);
}

}  // namespace
}  // namespace swarmplan::frontend
