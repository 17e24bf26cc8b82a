// The Topo-PRM stages (topo_stages.h) on hand-built roadmaps, and the stages chained by hand
// giving what TopoPrm::search gives.
#include "swarmplan/frontend/topo_stages.h"

#include <gtest/gtest.h>

#include "frontend_test_util.h"
#include "swarmplan/common/rng.h"

namespace swarmplan::frontend::topo {
namespace {

/// start (0) and goal (1) joined by connector 3; guard 2 hangs off start through connector 4.
Roadmap danglingGuardRoadmap() {
  Roadmap rm;
  rm.pos = {Vec3(0, 0, 1), Vec3(4, 0, 1), Vec3(0, 3, 1), Vec3(2, 0.5, 1), Vec3(0, 1.5, 1)};
  rm.kind = {TopoNodeKind::kStart, TopoNodeKind::kGoal, TopoNodeKind::kGuard,
             TopoNodeKind::kConnector, TopoNodeKind::kConnector};
  rm.guards = {kStartNode, kGoalNode, 2};
  rm.connectors = {{3, 0, 1}, {4, 0, 2}};
  return rm;
}

TEST(TopoStages, DeadEndGuardAndItsConnectorArePruned) {
  const Roadmap rm = danglingGuardRoadmap();
  const PrunedGraph g = pruneDeadEnds(rm, rm.pos[kGoalNode]);
  EXPECT_EQ(g.alive, (std::vector<char>{1, 1, 0, 1, 0}));
  EXPECT_EQ(g.adj[kStartNode], (std::vector<int>{3}));
  EXPECT_EQ(g.adj[kGoalNode], (std::vector<int>{3}));
  EXPECT_EQ(g.adj[3], (std::vector<int>{1, 0}));  // nearest the goal first
  const TopoGraph out = exportGraph(rm, g);
  EXPECT_EQ(out.positions.size(), 3u);
  EXPECT_EQ(out.edges.size(), 2u);
  const RawPaths raw = enumeratePaths(g, TopoPrmOptions{});
  ASSERT_EQ(raw.nodes.size(), 1u);
  EXPECT_EQ(raw.nodes[0], (std::vector<int>{0, 3, 1}));
  EXPECT_FALSE(raw.truncated);
}

TEST(TopoStages, FewestNodesFirstAndTheStraightLineInFront) {
  Roadmap rm = danglingGuardRoadmap();
  RawPaths raw;
  raw.nodes = {{0, 4, 2, 3, 1}, {0, 3, 1}};
  TopoPrmOptions o;
  o.max_short_paths = 1;
  const std::vector<Path> c = keepFewestNodes(rm, raw, true, o);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0], (Path{rm.pos[0], rm.pos[1]}));
  EXPECT_EQ(c[1], (Path{rm.pos[0], rm.pos[3], rm.pos[1]}));
}

TEST(TopoStages, ChainedByHandTheyAreTheSearch) {
  const testing::TestWorld w({Vec3(-5, -5, 0), Vec3(5, 5, 2)}, 0.1,
                             {testing::box(Vec3(-0.5, -1, 0), Vec3(0.5, 1, 2))});
  const Vec3 s(-3, 0, 1), g(3, 0, 1);
  const TopoPrmOptions o;
  const TopoResult full = TopoPrm(o).search(s, g, w.inflated, w.field, std::uint64_t{7});
  ASSERT_TRUE(full.ok()) << full.reason;

  const VisibilityChecker vis(w.inflated);
  Rng rng(7);
  const Roadmap rm = sampleRoadmap(s, g, w.inflated.bounds(), vis, w.field, o, rng);
  const PrunedGraph graph = pruneDeadEnds(rm, g);
  const RawPaths raw = enumeratePaths(graph, o);
  const std::vector<Path> candidates = keepFewestNodes(rm, raw, vis.visible(s, g), o);
  const DistinctPaths distinct = shortenAndFilter(candidates, vis, w.field, o);
  const std::vector<Path> paths = selectK(distinct, w.inflated, o);
  EXPECT_EQ(rm.samples_drawn, full.stats.samples_drawn);
  EXPECT_EQ(static_cast<int>(rm.guards.size()), full.stats.guards);
  EXPECT_EQ(raw.expansions, full.stats.dfs_expansions);
  EXPECT_EQ(static_cast<int>(distinct.distinct.size()), full.stats.paths_after_pruning);
  EXPECT_EQ(paths, full.paths);
  EXPECT_GE(paths.size(), 2u);  // left and right of the box
}

}  // namespace
}  // namespace swarmplan::frontend::topo
