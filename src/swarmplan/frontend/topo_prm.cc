#include "swarmplan/frontend/topo_prm.h"

#include <fmt/format.h>

#include <optional>
#include <string>
#include <utility>

#include "swarmplan/common/check.h"
#include "swarmplan/frontend/topo_stages.h"
#include "swarmplan/frontend/visibility.h"

namespace swarmplan::frontend {

const char* toString(TopoStatus status) {
  switch (status) {
    case TopoStatus::kSuccess:
      return "success";
    case TopoStatus::kStartEqualsGoal:
      return "start equals goal";
    case TopoStatus::kStartOutsideMap:
      return "start outside map";
    case TopoStatus::kGoalOutsideMap:
      return "goal outside map";
    case TopoStatus::kStartInCollision:
      return "start in collision";
    case TopoStatus::kGoalInCollision:
      return "goal in collision";
    case TopoStatus::kNoPath:
      return "no path";
  }
  return "unknown";
}

namespace {

TopoResult failure(TopoStatus status, std::string reason) {
  TopoResult r;
  r.status = status;
  r.reason = std::move(reason);
  return r;
}

std::string describe(const char* what, const Vec3& p, const char* where) {
  return fmt::format("{} ({:.3f}, {:.3f}, {:.3f}) is {}", what, p.x(), p.y(), p.z(), where);
}

/// Expected failures of the end points (statuses, never exceptions); nullopt when both are
/// usable.
std::optional<TopoResult> checkEndpoints(const Vec3& start, const Vec3& goal,
                                         const map::Bounds& bounds, const VisibilityChecker& vis,
                                         const TopoPrmOptions& o) {
  if (!start.allFinite() || !bounds.contains(start)) {
    return failure(TopoStatus::kStartOutsideMap, describe("start", start, "outside the map"));
  }
  if (!goal.allFinite() || !bounds.contains(goal)) {
    return failure(TopoStatus::kGoalOutsideMap, describe("goal", goal, "outside the map"));
  }
  if ((goal - start).norm() <= o.same_point_tolerance_m) {
    TopoResult r = failure(TopoStatus::kStartEqualsGoal,
                           fmt::format("start and goal are {:.2e} m apart (tolerance {} m)",
                                       (goal - start).norm(), o.same_point_tolerance_m));
    r.paths.push_back(Path{start, goal});
    r.stats.paths_returned = 1;
    return r;
  }
  if (!vis.free(start)) {
    return failure(TopoStatus::kStartInCollision, describe("start", start, "in an occupied voxel"));
  }
  if (!vis.free(goal)) {
    return failure(TopoStatus::kGoalInCollision, describe("goal", goal, "in an occupied voxel"));
  }
  return std::nullopt;
}

}  // namespace

TopoPrm::TopoPrm(TopoPrmOptions options) : options_(std::move(options)) {
  const TopoPrmOptions& o = options_;
  SP_CHECK(
      o.inflation_along_m >= 0.0 && o.inflation_lateral_m >= 0.0 && o.inflation_vertical_m >= 0.0,
      "sampling inflations must be >= 0 (got {}, {}, {})", o.inflation_along_m,
      o.inflation_lateral_m, o.inflation_vertical_m);
  SP_CHECK(o.max_guard_distance_per_length >= 0.0,
           "max_guard_distance_per_length = {} must be >= 0", o.max_guard_distance_per_length);
  SP_CHECK(o.min_clearance_m >= 0.0, "min_clearance_m = {} must be >= 0", o.min_clearance_m);
  SP_CHECK(o.max_samples >= 0, "max_samples = {} must be >= 0", o.max_samples);
  SP_CHECK(o.max_raw_paths >= 1, "max_raw_paths = {} must be >= 1", o.max_raw_paths);
  SP_CHECK(o.max_dfs_expansions >= 1, "max_dfs_expansions = {} must be >= 1", o.max_dfs_expansions);
  SP_CHECK(o.max_short_paths >= 1, "max_short_paths = {} must be >= 1", o.max_short_paths);
  SP_CHECK(o.max_paths >= 1, "max_paths = {} must be >= 1", o.max_paths);
  SP_CHECK(o.max_length_ratio >= 1.0, "max_length_ratio = {} must be >= 1", o.max_length_ratio);
  SP_CHECK(o.shortcut_step_voxels > 0.0, "shortcut_step_voxels = {} must be > 0",
           o.shortcut_step_voxels);
  SP_CHECK(o.push_clearance_m >= 0.0, "push_clearance_m = {} must be >= 0", o.push_clearance_m);
  SP_CHECK(o.same_point_tolerance_m >= 0.0, "same_point_tolerance_m = {} must be >= 0",
           o.same_point_tolerance_m);
  for (const UvdOptions* u : {&o.uvd, &o.connector_uvd}) {
    SP_CHECK(u->max_points >= 2 && u->points_per_resolution > 0.0,
             "UVD max_points = {} must be >= 2 and points_per_resolution = {} > 0", u->max_points,
             u->points_per_resolution);
  }
}

TopoResult TopoPrm::search(const Vec3& start, const Vec3& goal,
                           const map::OccupancyGrid& inflated_grid, const map::DistanceField& field,
                           std::uint64_t seed) const {
  Rng rng(seed);
  return search(start, goal, inflated_grid, field, rng);
}

TopoResult TopoPrm::search(const Vec3& start, const Vec3& goal,
                           const map::OccupancyGrid& inflated_grid, const map::DistanceField& field,
                           Rng& rng) const {
  const TopoPrmOptions& o = options_;
  const VisibilityChecker vis(inflated_grid);
  if (auto fail = checkEndpoints(start, goal, inflated_grid.bounds(), vis, o)) {
    return std::move(*fail);
  }
  TopoResult result;
  TopoStats& stats = result.stats;

  // (1) Roadmap: guards and connectors, UVD-redundant connectors merged.
  const topo::Roadmap roadmap =
      topo::sampleRoadmap(start, goal, inflated_grid.bounds(), vis, field, o, rng);
  stats.samples_drawn = roadmap.samples_drawn;
  stats.converged = roadmap.converged;
  stats.samples_rejected = roadmap.samples_rejected;
  stats.connectors_replaced = roadmap.connectors_replaced;
  stats.guards = static_cast<int>(roadmap.guards.size());
  stats.connectors = static_cast<int>(roadmap.connectors.size());

  // (2) Dead-end pruning.
  const topo::PrunedGraph graph = topo::pruneDeadEnds(roadmap, goal);
  result.graph = topo::exportGraph(roadmap, graph);
  stats.nodes_after_pruning = static_cast<int>(result.graph.positions.size());

  // (3) Capped DFS enumeration of start->goal paths.
  const topo::RawPaths raw = topo::enumeratePaths(graph, o);
  stats.dfs_expansions = raw.expansions;
  stats.dfs_truncated = raw.truncated;
  stats.raw_paths = static_cast<int>(raw.nodes.size());

  // (4) Fewest nodes, shortcut, one per UVD class, K of them.
  const bool straight = vis.visible(start, goal);
  if (straight) ++stats.raw_paths;
  const std::vector<Path> candidates = topo::keepFewestNodes(roadmap, raw, straight, o);
  stats.short_paths = static_cast<int>(candidates.size());
  if (candidates.empty()) {
    result.status = TopoStatus::kNoPath;
    result.reason = fmt::format(
        "no start->goal path: {} samples ({} rejected), {} guards, {} connectors, {} nodes after "
        "pruning",
        stats.samples_drawn, stats.samples_rejected, stats.guards, stats.connectors,
        stats.nodes_after_pruning);
    return result;
  }
  const topo::DistinctPaths distinct = topo::shortenAndFilter(candidates, vis, field, o);
  stats.paths_after_pruning = static_cast<int>(distinct.distinct.size());
  result.paths = topo::selectK(distinct, inflated_grid, o);
  stats.paths_returned = static_cast<int>(result.paths.size());
  if (result.paths.empty()) {
    result.status = TopoStatus::kNoPath;
    result.reason = "every candidate failed the final line-of-sight verification";
    return result;
  }
  result.status = TopoStatus::kSuccess;
  result.reason = fmt::format("{} distinct paths ({} raw, {} after UVD pruning)",
                              stats.paths_returned, stats.raw_paths, stats.paths_after_pruning);
  return result;
}

}  // namespace swarmplan::frontend
