// The stages of TopoPrm::search (topo_prm.h), in order, each taking and returning values:
//
//   sampleRoadmap      visibility PRM: guards and connectors, UVD-redundant connectors merged
//   pruneDeadEnds      drop guards with <= 1 connector, adjacency sorted towards the goal
//   enumeratePaths     capped DFS over the pruned graph (node sequences)
//   keepFewestNodes    the straight line (if visible) + the max_short_paths with fewest nodes
//   shortenAndFilter   shortcut each, keep one per UVD class (the shortest)
//   selectK            length ratio, K = max_paths, final map::lineOfSight verification
//
// Internal to the front end (topo_roadmap.cc, topo_paths.cc); the tests use TopoPrm.
#pragma once

#include <cstddef>
#include <vector>

#include "swarmplan/common/rng.h"
#include "swarmplan/common/types.h"
#include "swarmplan/frontend/topo_prm.h"
#include "swarmplan/frontend/visibility.h"
#include "swarmplan/map/distance_field.h"
#include "swarmplan/map/occupancy_grid.h"

namespace swarmplan::frontend::topo {

constexpr int kStartNode = 0;
constexpr int kGoalNode = 1;

/// A connector node between two guards that it sees (and only those).
struct Connector {
  int node;
  int g1;  // g1 < g2
  int g2;
};

/// The visibility roadmap (node 0 = start, node 1 = goal, both guards) and the sampling counts.
struct Roadmap {
  std::vector<Vec3> pos;
  std::vector<TopoNodeKind> kind;
  std::vector<int> guards;
  std::vector<Connector> connectors;
  int samples_drawn = 0;
  int samples_rejected = 0;
  int connectors_replaced = 0;
  bool converged = false;
};

/// The roadmap after dead-end pruning.
struct PrunedGraph {
  std::vector<char> alive;            ///< per roadmap node
  std::vector<std::vector<int>> adj;  ///< alive edges, neighbours nearest the goal first
};

/// Simple start->goal node sequences found by the DFS.
struct RawPaths {
  std::vector<std::vector<int>> nodes;
  int expansions = 0;
  bool truncated = false;  ///< a DFS cap was hit
};

/// Shortcut candidates and the indices of one per UVD class, shortest first.
struct DistinctPaths {
  std::vector<Path> paths;      ///< shortcut candidates, in keepFewestNodes' order
  std::vector<double> lengths;  ///< of paths
  std::vector<std::size_t> distinct;
};

/// Step (1): draws up to max_samples points in the box aligned with start->goal (Rng order:
/// three uniforms per draw) and connects each (guard, connector, UVD-redundant or ignored).
Roadmap sampleRoadmap(const Vec3& start, const Vec3& goal, const map::Bounds& bounds,
                      const VisibilityChecker& vis, const map::DistanceField& field,
                      const TopoPrmOptions& o, Rng& rng);
/// Step (2): guards other than start/goal with <= 1 connector go, repeatedly; the adjacency of
/// what is left, neighbours sorted by distance to the goal (then index).
PrunedGraph pruneDeadEnds(const Roadmap& roadmap, const Vec3& goal);
/// The pruned graph for the caller (alive nodes only, remapped).
TopoGraph exportGraph(const Roadmap& roadmap, const PrunedGraph& graph);

/// Step (3): iterative DFS from start to goal, capped by max_raw_paths / max_dfs_expansions.
RawPaths enumeratePaths(const PrunedGraph& graph, const TopoPrmOptions& o);
/// Step (4a): the straight line when start sees goal, then the max_short_paths raw paths with
/// fewest nodes (ties: shorter first), as positions.
std::vector<Path> keepFewestNodes(const Roadmap& roadmap, const RawPaths& raw,
                                  bool straight_line_visible, const TopoPrmOptions& o);
/// Step (4b): shortcut every candidate, keep the shortest of each UVD class.
DistinctPaths shortenAndFilter(const std::vector<Path>& candidates, const VisibilityChecker& vis,
                               const map::DistanceField& field, const TopoPrmOptions& o);
/// Step (4c): up to K = max_paths distinct paths no longer than max_length_ratio times the
/// shortest, every segment verified with map::lineOfSight.
std::vector<Path> selectK(const DistinctPaths& distinct, const map::OccupancyGrid& grid,
                          const TopoPrmOptions& o);

}  // namespace swarmplan::frontend::topo
