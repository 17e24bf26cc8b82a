#include "swarmplan/frontend/astar.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>
#include <unordered_map>
#include <vector>

#include "swarmplan/common/check.h"
#include "swarmplan/frontend/path_utils.h"
#include "swarmplan/frontend/visibility.h"

namespace swarmplan::frontend {

const char* toString(AStarStatus status) {
  switch (status) {
    case AStarStatus::kSuccess:
      return "success";
    case AStarStatus::kStartOutsideMap:
      return "start outside map";
    case AStarStatus::kGoalOutsideMap:
      return "goal outside map";
    case AStarStatus::kStartInCollision:
      return "start in collision";
    case AStarStatus::kGoalInCollision:
      return "goal in collision";
    case AStarStatus::kNoPath:
      return "no path";
    case AStarStatus::kExpansionLimit:
      return "expansion limit";
  }
  return "unknown";
}

namespace {

/// Nearest free voxel to idx within radius (idx itself first); false when none.
bool snapToFree(const map::OccupancyGrid& grid, const Vec3i& idx, int radius, Vec3i* out) {
  if (!grid.occupied(idx)) {
    *out = idx;
    return true;
  }
  int best_d2 = -1;
  for (int dz = -radius; dz <= radius; ++dz) {
    for (int dy = -radius; dy <= radius; ++dy) {
      for (int dx = -radius; dx <= radius; ++dx) {
        const int d2 = dx * dx + dy * dy + dz * dz;
        if (d2 == 0 || d2 > radius * radius) continue;
        if (best_d2 >= 0 && d2 >= best_d2) continue;
        const Vec3i c = idx + Vec3i(dx, dy, dz);
        if (grid.occupied(c)) continue;
        best_d2 = d2;
        *out = c;
      }
    }
  }
  return best_d2 >= 0;
}

/// 3-D octile distance between voxels, in voxels (sorted deltas a >= b >= c).
double octile(const Vec3i& a, const Vec3i& b) {
  int d[3] = {std::abs(a.x() - b.x()), std::abs(a.y() - b.y()), std::abs(a.z() - b.z())};
  std::sort(d, d + 3);
  constexpr double kS2 = 1.4142135623730951;
  constexpr double kS3 = 1.7320508075688772;
  return kS3 * d[0] + kS2 * (d[1] - d[0]) + (d[2] - d[1]);
}

/// One of the 26 moves: offset, cost in voxels, and the cells of the 3x3x3 neighbourhood (bit
/// (dx+1) + 3(dy+1) + 9(dz+1)) that must be free: every non-zero sub-offset of the move.
struct Move {
  Vec3i delta;
  double cost;
  std::uint32_t required_free;
};

std::vector<Move> makeMoves() {
  std::vector<Move> moves;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int axes = (dx != 0) + (dy != 0) + (dz != 0);
        if (axes == 0) continue;
        Move m{Vec3i(dx, dy, dz), std::sqrt(static_cast<double>(axes)), 0};
        for (int sub = 1; sub < 8; ++sub) {
          const int sx = (sub & 1) ? dx : 0, sy = (sub & 2) ? dy : 0, sz = (sub & 4) ? dz : 0;
          if (sx == 0 && sy == 0 && sz == 0) continue;
          m.required_free |= 1u << ((sx + 1) + 3 * (sy + 1) + 9 * (sz + 1));
        }
        moves.push_back(m);
      }
    }
  }
  return moves;
}

struct NodeRecord {
  Vec3i idx;
  double g;
  int parent;
  bool closed;
};

/// Voxel -> node index: a dense table for grids up to max_dense_voxels, a hash map beyond (so
/// memory stays bounded by the expansions on huge maps).
class NodeIndex {
 public:
  NodeIndex(std::size_t voxels, std::size_t max_dense, std::size_t reserve) {
    dense_ = voxels <= max_dense;
    if (dense_) {
      slots_.assign(voxels, -1);
    } else {
      map_.reserve(reserve);
    }
  }
  /// Index stored for key, inserting `value` first when absent; second = inserted.
  std::pair<int, bool> tryEmplace(std::size_t key, int value) {
    if (dense_) {
      int& slot = slots_[key];
      if (slot >= 0) return {slot, false};
      slot = value;
      return {value, true};
    }
    auto [it, inserted] = map_.try_emplace(key, value);
    return {it->second, inserted};
  }

 private:
  bool dense_ = true;
  std::vector<int> slots_;
  std::unordered_map<std::size_t, int> map_;
};

struct OpenEntry {
  double f;
  double g;
  int node;
};

struct OpenGreater {
  bool operator()(const OpenEntry& a, const OpenEntry& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;  // prefer deeper nodes on ties
    return a.node > b.node;
  }
};

/// The explored part of the grid: nodes with their parents, the goal's node if reached.
struct SearchTree {
  std::vector<NodeRecord> nodes;
  int goal_node = -1;
  int expansions = 0;
  bool expansion_limit = false;  ///< stopped by max_expansions before reaching the goal
};

/// Weighted A* over the 26-connected free voxels from s_idx to g_idx (octile heuristic, no
/// corner cutting).
SearchTree expandSearch(const map::OccupancyGrid& grid, const Vec3i& s_idx, const Vec3i& g_idx,
                        const AStarOptions& options) {
  const double w = options.heuristic_weight;
  SearchTree t;
  std::vector<NodeRecord>& nodes = t.nodes;
  const std::size_t reserve = static_cast<std::size_t>(std::min(options.max_expansions, 1 << 16));
  NodeIndex index_of(grid.voxelCount(), options.max_dense_voxels, reserve);
  nodes.reserve(reserve);
  std::priority_queue<OpenEntry, std::vector<OpenEntry>, OpenGreater> open;
  const std::vector<Move> moves = makeMoves();

  nodes.push_back({s_idx, 0.0, -1, false});
  index_of.tryEmplace(grid.linear(s_idx), 0);
  open.push({w * octile(s_idx, g_idx), 0.0, 0});

  while (!open.empty()) {
    const OpenEntry top = open.top();
    open.pop();
    NodeRecord& cur = nodes[top.node];
    if (cur.closed || top.g > cur.g) continue;
    cur.closed = true;
    if (cur.idx == g_idx) {
      t.goal_node = top.node;
      break;
    }
    if (t.expansions >= options.max_expansions) {
      t.expansion_limit = true;
      break;
    }
    ++t.expansions;
    const Vec3i cidx = cur.idx;
    const double cg = cur.g;  // `cur` may dangle once nodes grows
    // Occupancy of the 3x3x3 neighbourhood as a bit mask, read once per expansion.
    std::uint32_t occupied_mask = 0;
    for (int c = 0; c < 27; ++c) {
      const Vec3i n = cidx + Vec3i(c % 3 - 1, (c / 3) % 3 - 1, c / 9 - 1);
      if (grid.occupied(n)) occupied_mask |= 1u << c;
    }
    for (const Move& move : moves) {
      // No corner cutting: every voxel of the block spanned by the move must be free.
      if ((occupied_mask & move.required_free) != 0) continue;
      const Vec3i n = cidx + move.delta;
      const double ng = cg + move.cost;
      const auto [node, inserted] =
          index_of.tryEmplace(grid.linear(n), static_cast<int>(nodes.size()));
      if (inserted) {
        nodes.push_back({n, ng, top.node, false});
      } else {
        NodeRecord& rec = nodes[node];
        if (rec.closed || ng >= rec.g) continue;
        rec.g = ng;
        rec.parent = top.node;
      }
      open.push({ng + w * octile(n, g_idx), ng, node});
    }
  }
  return t;
}

/// The voxel path from the tree's root to its goal node, with the exact end points, optionally
/// shortcut by visibility.
Path tracePath(const SearchTree& t, const map::OccupancyGrid& grid, const Vec3& start_point,
               const Vec3& goal_point, bool simplify) {
  std::vector<Vec3i> voxels;
  for (int n = t.goal_node; n >= 0; n = t.nodes[n].parent) voxels.push_back(t.nodes[n].idx);
  std::reverse(voxels.begin(), voxels.end());
  Path path;
  path.reserve(voxels.size());
  path.push_back(start_point);
  for (std::size_t i = 1; i + 1 < voxels.size(); ++i) path.push_back(grid.toCenter(voxels[i]));
  path.push_back(goal_point);
  if (simplify) {
    const VisibilityChecker vis(grid);
    ShortcutOptions sc;
    sc.push_clearance_m = 0.0;
    sc.step_m = 1e9;  // candidates are the voxel centres themselves
    sc.max_points = 0;
    path = shortcutPath(path, vis, nullptr, sc);
  }
  return path;
}

}  // namespace

AStar::AStar(AStarOptions options) : options_(options) {
  SP_CHECK(options_.max_expansions >= 1, "max_expansions = {} must be >= 1",
           options_.max_expansions);
  SP_CHECK(options_.snap_radius_voxels >= 0, "snap_radius_voxels = {} must be >= 0",
           options_.snap_radius_voxels);
  SP_CHECK(options_.heuristic_weight >= 1.0, "heuristic_weight = {} must be >= 1",
           options_.heuristic_weight);
}

AStarResult AStar::search(const Vec3& start, const Vec3& goal,
                          const map::OccupancyGrid& grid) const {
  AStarResult r;
  const map::Bounds& bounds = grid.bounds();
  if (!start.allFinite() || !bounds.contains(start)) {
    r.status = AStarStatus::kStartOutsideMap;
    r.reason = fmt::format("start ({:.3f}, {:.3f}, {:.3f}) is outside the map", start.x(),
                           start.y(), start.z());
    return r;
  }
  if (!goal.allFinite() || !bounds.contains(goal)) {
    r.status = AStarStatus::kGoalOutsideMap;
    r.reason = fmt::format("goal ({:.3f}, {:.3f}, {:.3f}) is outside the map", goal.x(), goal.y(),
                           goal.z());
    return r;
  }
  const Vec3i start_raw = grid.toIndex(start);
  const Vec3i goal_raw = grid.toIndex(goal);
  Vec3i s_idx;
  Vec3i g_idx;
  if (!snapToFree(grid, start_raw, options_.snap_radius_voxels, &s_idx)) {
    r.status = AStarStatus::kStartInCollision;
    r.reason =
        fmt::format("start voxel ({}, {}, {}) is occupied and no free voxel is within {}",
                    start_raw.x(), start_raw.y(), start_raw.z(), options_.snap_radius_voxels);
    return r;
  }
  if (!snapToFree(grid, goal_raw, options_.snap_radius_voxels, &g_idx)) {
    r.status = AStarStatus::kGoalInCollision;
    r.reason = fmt::format("goal voxel ({}, {}, {}) is occupied and no free voxel is within {}",
                           goal_raw.x(), goal_raw.y(), goal_raw.z(), options_.snap_radius_voxels);
    return r;
  }
  r.start_snapped = s_idx != start_raw;
  r.goal_snapped = g_idx != goal_raw;
  const Vec3 start_point = r.start_snapped ? grid.toCenter(s_idx) : start;
  const Vec3 goal_point = r.goal_snapped ? grid.toCenter(g_idx) : goal;

  if (s_idx == g_idx) {
    r.status = AStarStatus::kSuccess;
    r.reason = "start and goal share a voxel";
    r.path = {start_point, goal_point};
    return r;
  }

  const std::uint64_t revision = grid.revision();
  for (const Failure& f : failures_) {
    if (f.revision == revision && f.start == s_idx && f.goal == g_idx) {
      ++cached_failures_;
      return f.result;
    }
  }
  const SearchTree tree = expandSearch(grid, s_idx, g_idx, options_);
  r.expansions = tree.expansions;
  if (tree.expansion_limit || tree.goal_node < 0) {
    if (tree.expansion_limit) {
      r.status = AStarStatus::kExpansionLimit;
      r.reason = fmt::format("expansion limit {} reached", options_.max_expansions);
    } else {
      r.status = AStarStatus::kNoPath;
      r.reason = fmt::format("goal unreachable from start ({} voxels expanded)", r.expansions);
    }
    if (failures_.size() == kFailuresKept) failures_.erase(failures_.begin());
    failures_.push_back({revision, s_idx, g_idx, r});
    return r;
  }
  r.grid_cost_m = tree.nodes[tree.goal_node].g * grid.resolution();
  r.path = tracePath(tree, grid, start_point, goal_point, options_.simplify);
  r.status = AStarStatus::kSuccess;
  r.reason = fmt::format("{} waypoints, {} expansions", r.path.size(), r.expansions);
  return r;
}

}  // namespace swarmplan::frontend
