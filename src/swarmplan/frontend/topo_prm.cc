#include "swarmplan/frontend/topo_prm.h"

#include <fmt/format.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "swarmplan/common/check.h"
#include "swarmplan/frontend/path_utils.h"
#include "swarmplan/frontend/visibility.h"
#include "swarmplan/map/raycast.h"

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

constexpr int kStartNode = 0;
constexpr int kGoalNode = 1;

struct Connector {
  int node;
  int g1;  // g1 < g2
  int g2;
};

/// Sampling box aligned with start->goal. axes columns: along, lateral (horizontal), third.
struct SamplingBox {
  Vec3 center;
  Mat3 axes;
  Vec3 half_extents;
};

SamplingBox makeSamplingBox(const Vec3& start, const Vec3& goal, const TopoPrmOptions& o) {
  const Vec3 d = goal - start;
  const double length = d.norm();
  const Vec3 along = d / length;
  // Lateral = horizontal and perpendicular to start->goal. When the goal is (nearly) straight
  // above or below the start that cross product vanishes: fall back to world y projected
  // perpendicular to the along axis, which is well conditioned there.
  Vec3 lateral = Vec3::UnitZ().cross(along);
  if (lateral.norm() < 1e-3) lateral = Vec3::UnitY() - along * along.y();
  lateral.normalize();
  const Vec3 third = along.cross(lateral).normalized();
  SamplingBox box;
  box.center = 0.5 * (start + goal);
  box.axes.col(0) = along;
  box.axes.col(1) = lateral;
  box.axes.col(2) = third;
  box.half_extents =
      Vec3(0.5 * length + o.inflation_along_m, o.inflation_lateral_m, o.inflation_vertical_m);
  return box;
}

double polylineLength3(const Vec3& a, const Vec3& b, const Vec3& c) {
  return (b - a).norm() + (c - b).norm();
}

TopoResult failure(TopoStatus status, std::string reason) {
  TopoResult r;
  r.status = status;
  r.reason = std::move(reason);
  return r;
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
  const map::Bounds& bounds = inflated_grid.bounds();
  const VisibilityChecker vis(inflated_grid);

  // ---- End point checks (expected failures: statuses, never exceptions). ----
  if (!start.allFinite() || !bounds.contains(start)) {
    return failure(TopoStatus::kStartOutsideMap,
                   fmt::format("start ({:.3f}, {:.3f}, {:.3f}) is outside the map", start.x(),
                               start.y(), start.z()));
  }
  if (!goal.allFinite() || !bounds.contains(goal)) {
    return failure(TopoStatus::kGoalOutsideMap,
                   fmt::format("goal ({:.3f}, {:.3f}, {:.3f}) is outside the map", goal.x(),
                               goal.y(), goal.z()));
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
    return failure(TopoStatus::kStartInCollision,
                   fmt::format("start ({:.3f}, {:.3f}, {:.3f}) is in an occupied voxel", start.x(),
                               start.y(), start.z()));
  }
  if (!vis.free(goal)) {
    return failure(TopoStatus::kGoalInCollision,
                   fmt::format("goal ({:.3f}, {:.3f}, {:.3f}) is in an occupied voxel", goal.x(),
                               goal.y(), goal.z()));
  }

  TopoResult result;
  TopoStats& stats = result.stats;

  // ---- Roadmap: guards and connectors (node 0 = start, node 1 = goal, both guards). ----
  std::vector<Vec3> pos;
  std::vector<TopoNodeKind> kind;
  pos.reserve(static_cast<std::size_t>(o.max_samples) + 2);
  kind.reserve(pos.capacity());
  pos.push_back(start);
  kind.push_back(TopoNodeKind::kStart);
  pos.push_back(goal);
  kind.push_back(TopoNodeKind::kGoal);
  std::vector<int> guards = {kStartNode, kGoalNode};
  std::vector<Connector> connectors;

  const SamplingBox box = makeSamplingBox(start, goal, o);
  const double guard_r = o.max_guard_distance_m > 0.0
                             ? std::max(o.max_guard_distance_m,
                                        o.max_guard_distance_per_length * (goal - start).norm())
                             : -1.0;
  const double max_guard_d2 = guard_r > 0.0 ? guard_r * guard_r : -1.0;
  int idle = 0;  // consecutive draws that added no guard
  for (int s = 0; s < o.max_samples; ++s) {
    if (o.max_idle_samples > 0 && idle >= o.max_idle_samples) {
      stats.converged = true;
      break;
    }
    ++stats.samples_drawn;
    ++idle;
    const Vec3 u(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    const Vec3 p = box.center + box.axes * u.cwiseProduct(box.half_extents);
    if (!bounds.contains(p) || !vis.free(p) || field.distance(p) < o.min_clearance_m) {
      ++stats.samples_rejected;
      continue;
    }
    int seen[2] = {-1, -1};
    int num_seen = 0;
    for (const int g : guards) {
      if (max_guard_d2 > 0.0 && (pos[g] - p).squaredNorm() > max_guard_d2) continue;
      if (!vis.visible(p, pos[g])) continue;
      if (num_seen < 2) seen[num_seen] = g;
      if (++num_seen > 2) break;
    }
    if (num_seen == 0) {
      idle = 0;
      guards.push_back(static_cast<int>(pos.size()));
      pos.push_back(p);
      kind.push_back(TopoNodeKind::kGuard);
      continue;
    }
    if (num_seen != 2) continue;
    const int g1 = std::min(seen[0], seen[1]);
    const int g2 = std::max(seen[0], seen[1]);
    bool redundant = false;
    const Path candidate = {pos[g1], p, pos[g2]};
    for (const Connector& c : connectors) {
      if (c.g1 != g1 || c.g2 != g2) continue;
      const Path existing = {pos[g1], pos[c.node], pos[g2]};
      if (uvdEquivalent(candidate, existing, vis, o.connector_uvd)) {
        redundant = true;
        if (polylineLength3(pos[g1], p, pos[g2]) < polylineLength3(pos[g1], pos[c.node], pos[g2])) {
          pos[c.node] = p;
          ++stats.connectors_replaced;
        }
        break;
      }
    }
    if (redundant) continue;
    connectors.push_back({static_cast<int>(pos.size()), g1, g2});
    pos.push_back(p);
    kind.push_back(TopoNodeKind::kConnector);
  }
  stats.guards = static_cast<int>(guards.size());
  stats.connectors = static_cast<int>(connectors.size());

  // ---- Dead-end pruning: drop guards (other than start/goal) with <= 1 connector, repeatedly.
  const std::size_t num_nodes = pos.size();
  std::vector<int> degree(num_nodes, 0);
  std::vector<char> alive(num_nodes, 1);
  std::vector<std::vector<int>> guard_connectors(num_nodes);
  for (std::size_t ci = 0; ci < connectors.size(); ++ci) {
    const Connector& c = connectors[ci];
    degree[c.node] = 2;
    ++degree[c.g1];
    ++degree[c.g2];
    guard_connectors[c.g1].push_back(static_cast<int>(ci));
    guard_connectors[c.g2].push_back(static_cast<int>(ci));
  }
  std::vector<int> work;
  for (const int g : guards) {
    if (g != kStartNode && g != kGoalNode && degree[g] <= 1) work.push_back(g);
  }
  while (!work.empty()) {
    const int g = work.back();
    work.pop_back();
    if (!alive[g]) continue;
    alive[g] = 0;
    for (const int ci : guard_connectors[g]) {
      const Connector& c = connectors[ci];
      if (!alive[c.node]) continue;
      alive[c.node] = 0;
      const int other = c.g1 == g ? c.g2 : c.g1;
      if (alive[other] && --degree[other] <= 1 && other != kStartNode && other != kGoalNode) {
        work.push_back(other);
      }
    }
  }

  // Adjacency of the pruned graph, neighbours sorted by distance to the goal (then index) so that
  // the capped DFS meets direct paths first.
  std::vector<std::vector<int>> adj(num_nodes);
  for (const Connector& c : connectors) {
    if (!alive[c.node] || !alive[c.g1] || !alive[c.g2]) continue;
    adj[c.node] = {c.g1, c.g2};
    adj[c.g1].push_back(c.node);
    adj[c.g2].push_back(c.node);
  }
  std::vector<double> to_goal(num_nodes);
  for (std::size_t i = 0; i < num_nodes; ++i) to_goal[i] = (pos[i] - goal).squaredNorm();
  for (auto& list : adj) {
    std::sort(list.begin(), list.end(), [&](int a, int b) {
      return to_goal[a] != to_goal[b] ? to_goal[a] < to_goal[b] : a < b;
    });
  }

  // Graph for the caller (alive nodes only, remapped).
  {
    std::vector<int> remap(num_nodes, -1);
    for (std::size_t i = 0; i < num_nodes; ++i) {
      if (!alive[i]) continue;
      remap[i] = static_cast<int>(result.graph.positions.size());
      result.graph.positions.push_back(pos[i]);
      result.graph.kinds.push_back(kind[i]);
    }
    for (const Connector& c : connectors) {
      if (!alive[c.node] || !alive[c.g1] || !alive[c.g2]) continue;
      result.graph.edges.emplace_back(remap[c.g1], remap[c.node]);
      result.graph.edges.emplace_back(remap[c.node], remap[c.g2]);
    }
    stats.nodes_after_pruning = static_cast<int>(result.graph.positions.size());
  }

  // ---- Enumerate simple start->goal paths by an iterative, capped DFS. ----
  std::vector<std::vector<int>> raw_paths;
  {
    std::vector<char> on_path(num_nodes, 0);
    std::vector<int> stack = {kStartNode};
    std::vector<std::size_t> next_child = {0};
    on_path[kStartNode] = 1;
    stats.dfs_expansions = 1;
    while (!stack.empty()) {
      if (static_cast<int>(raw_paths.size()) >= o.max_raw_paths ||
          stats.dfs_expansions >= o.max_dfs_expansions) {
        stats.dfs_truncated = true;
        break;
      }
      const int node = stack.back();
      std::size_t& k = next_child.back();
      if (k >= adj[node].size()) {
        on_path[node] = 0;
        stack.pop_back();
        next_child.pop_back();
        continue;
      }
      const int child = adj[node][k++];
      if (on_path[child]) continue;
      ++stats.dfs_expansions;
      if (child == kGoalNode) {
        raw_paths.push_back(stack);
        raw_paths.back().push_back(kGoalNode);
        continue;
      }
      on_path[child] = 1;
      stack.push_back(child);
      next_child.push_back(0);
    }
  }
  stats.raw_paths = static_cast<int>(raw_paths.size());

  // ---- Keep the candidates with the fewest nodes (ties: shorter first). ----
  std::vector<Path> candidates;
  if (vis.visible(start, goal)) {
    candidates.push_back(Path{start, goal});
    ++stats.raw_paths;
  }
  {
    std::vector<double> lengths(raw_paths.size(), 0.0);
    for (std::size_t i = 0; i < raw_paths.size(); ++i) {
      for (std::size_t j = 1; j < raw_paths[i].size(); ++j) {
        lengths[i] += (pos[raw_paths[i][j]] - pos[raw_paths[i][j - 1]]).norm();
      }
    }
    std::vector<std::size_t> order(raw_paths.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      if (raw_paths[a].size() != raw_paths[b].size()) {
        return raw_paths[a].size() < raw_paths[b].size();
      }
      return lengths[a] < lengths[b];
    });
    const std::size_t keep = std::min<std::size_t>(order.size(), o.max_short_paths);
    for (std::size_t i = 0; i < keep; ++i) {
      Path path;
      path.reserve(raw_paths[order[i]].size());
      for (const int n : raw_paths[order[i]]) path.push_back(pos[n]);
      candidates.push_back(std::move(path));
    }
  }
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

  // ---- Shortcut, then drop UVD-equivalent candidates (shortest of each class survives). ----
  ShortcutOptions sc;
  sc.step_m = o.shortcut_step_voxels * inflated_grid.resolution();
  sc.push_clearance_m = o.push_clearance_m;
  std::vector<Path> shortcut;
  std::vector<double> lengths;
  shortcut.reserve(candidates.size());
  for (const Path& c : candidates) {
    shortcut.push_back(shortcutPath(c, vis, &field, sc));
    lengths.push_back(pathLength(shortcut.back()));
  }
  std::vector<std::size_t> order(shortcut.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return lengths[a] < lengths[b]; });
  std::vector<std::size_t> distinct;
  for (const std::size_t i : order) {
    bool equivalent = false;
    for (const std::size_t j : distinct) {
      if (uvdEquivalent(shortcut[i], shortcut[j], vis, o.uvd)) {
        equivalent = true;
        break;
      }
    }
    if (!equivalent) distinct.push_back(i);
  }
  stats.paths_after_pruning = static_cast<int>(distinct.size());

  // ---- Length ratio and K; every returned segment verified with map::lineOfSight. ----
  const double shortest = lengths[distinct.front()];
  for (const std::size_t i : distinct) {
    if (static_cast<int>(result.paths.size()) >= o.max_paths) break;
    if (lengths[i] > o.max_length_ratio * shortest) break;
    const Path& path = shortcut[i];
    bool valid = true;
    for (std::size_t k = 1; k < path.size() && valid; ++k) {
      valid = map::lineOfSight(inflated_grid, path[k - 1], path[k]);
    }
    if (valid) result.paths.push_back(path);
  }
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
