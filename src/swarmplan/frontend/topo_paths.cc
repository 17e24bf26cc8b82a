// Topo-PRM steps (3) and (4): path enumeration on the pruned roadmap, then shortcutting, UVD
// filtering and the choice of the K returned paths (topo_stages.h).
#include <algorithm>
#include <numeric>

#include "swarmplan/frontend/path_utils.h"
#include "swarmplan/frontend/topo_stages.h"
#include "swarmplan/frontend/uvd.h"
#include "swarmplan/map/raycast.h"

namespace swarmplan::frontend::topo {

RawPaths enumeratePaths(const PrunedGraph& graph, const TopoPrmOptions& o) {
  RawPaths raw;
  std::vector<char> on_path(graph.adj.size(), 0);
  std::vector<int> stack = {kStartNode};
  std::vector<std::size_t> next_child = {0};
  on_path[kStartNode] = 1;
  raw.expansions = 1;
  while (!stack.empty()) {
    if (static_cast<int>(raw.nodes.size()) >= o.max_raw_paths ||
        raw.expansions >= o.max_dfs_expansions) {
      raw.truncated = true;
      break;
    }
    const int node = stack.back();
    std::size_t& k = next_child.back();
    if (k >= graph.adj[node].size()) {
      on_path[node] = 0;
      stack.pop_back();
      next_child.pop_back();
      continue;
    }
    const int child = graph.adj[node][k++];
    if (on_path[child]) continue;
    ++raw.expansions;
    if (child == kGoalNode) {
      raw.nodes.push_back(stack);
      raw.nodes.back().push_back(kGoalNode);
      continue;
    }
    on_path[child] = 1;
    stack.push_back(child);
    next_child.push_back(0);
  }
  return raw;
}

std::vector<Path> keepFewestNodes(const Roadmap& rm, const RawPaths& raw,
                                  bool straight_line_visible, const TopoPrmOptions& o) {
  std::vector<Path> candidates;
  if (straight_line_visible) candidates.push_back(Path{rm.pos[kStartNode], rm.pos[kGoalNode]});
  const auto& paths = raw.nodes;
  std::vector<double> lengths(paths.size(), 0.0);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    for (std::size_t j = 1; j < paths[i].size(); ++j) {
      lengths[i] += (rm.pos[paths[i][j]] - rm.pos[paths[i][j - 1]]).norm();
    }
  }
  std::vector<std::size_t> order(paths.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (paths[a].size() != paths[b].size()) return paths[a].size() < paths[b].size();
    return lengths[a] < lengths[b];
  });
  const std::size_t keep = std::min<std::size_t>(order.size(), o.max_short_paths);
  for (std::size_t i = 0; i < keep; ++i) {
    Path path;
    path.reserve(paths[order[i]].size());
    for (const int n : paths[order[i]]) path.push_back(rm.pos[n]);
    candidates.push_back(std::move(path));
  }
  return candidates;
}

DistinctPaths shortenAndFilter(const std::vector<Path>& candidates, const VisibilityChecker& vis,
                               const map::DistanceField& field, const TopoPrmOptions& o) {
  ShortcutOptions sc;
  sc.step_m = o.shortcut_step_voxels * vis.grid().resolution();
  sc.push_clearance_m = o.push_clearance_m;
  DistinctPaths out;
  out.paths.reserve(candidates.size());
  for (const Path& c : candidates) {
    out.paths.push_back(shortcutPath(c, vis, &field, sc));
    out.lengths.push_back(pathLength(out.paths.back()));
  }
  std::vector<std::size_t> order(out.paths.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return out.lengths[a] < out.lengths[b]; });
  // UVD equivalence classes: a path joins the class of the first (shorter) one it deforms into.
  for (const std::size_t i : order) {
    const bool equivalent = std::any_of(out.distinct.begin(), out.distinct.end(), [&](auto j) {
      return uvdEquivalent(out.paths[i], out.paths[j], vis, o.uvd);
    });
    if (!equivalent) out.distinct.push_back(i);
  }
  return out;
}

std::vector<Path> selectK(const DistinctPaths& d, const map::OccupancyGrid& grid,
                          const TopoPrmOptions& o) {
  std::vector<Path> selected;
  const double shortest = d.lengths[d.distinct.front()];
  for (const std::size_t i : d.distinct) {
    if (static_cast<int>(selected.size()) >= o.max_paths) break;
    if (d.lengths[i] > o.max_length_ratio * shortest) break;
    const Path& path = d.paths[i];
    bool valid = true;
    for (std::size_t k = 1; k < path.size() && valid; ++k) {
      valid = map::lineOfSight(grid, path[k - 1], path[k]);
    }
    if (valid) selected.push_back(path);
  }
  return selected;
}

}  // namespace swarmplan::frontend::topo
