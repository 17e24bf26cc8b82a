// Topo-PRM steps (1) and (2): the visibility roadmap of guards and connectors, then dead-end
// pruning (topo_stages.h).
#include <Eigen/Geometry>

#include <algorithm>

#include "swarmplan/frontend/topo_stages.h"
#include "swarmplan/frontend/uvd.h"

namespace swarmplan::frontend::topo {
namespace {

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

/// R squared: guards farther than R from a sample count as not visible (-1: no limit).
double maxGuardDistanceSquared(const Vec3& start, const Vec3& goal, const TopoPrmOptions& o) {
  const double guard_r = o.max_guard_distance_m > 0.0
                             ? std::max(o.max_guard_distance_m,
                                        o.max_guard_distance_per_length * (goal - start).norm())
                             : -1.0;
  return guard_r > 0.0 ? guard_r * guard_r : -1.0;
}

double polylineLength3(const Vec3& a, const Vec3& b, const Vec3& c) {
  return (b - a).norm() + (c - b).norm();
}

/// What connectSample did with a free sample.
enum class SampleUse { kGuard, kConnector, kUnused };

/// Visibility-PRM rule: a sample that sees no guard becomes a guard; one that sees exactly two
/// becomes a connector between them, unless an existing connector of the same two guards gives
/// a UVD-equivalent path (then the shorter of the two is kept in its place).
SampleUse connectSample(const Vec3& p, const VisibilityChecker& vis, double max_guard_d2,
                        const UvdOptions& connector_uvd, Roadmap& rm) {
  int seen[2] = {-1, -1};
  int num_seen = 0;
  for (const int g : rm.guards) {
    if (max_guard_d2 > 0.0 && (rm.pos[g] - p).squaredNorm() > max_guard_d2) continue;
    if (!vis.visible(p, rm.pos[g])) continue;
    if (num_seen < 2) seen[num_seen] = g;
    if (++num_seen > 2) break;
  }
  if (num_seen == 0) {
    rm.guards.push_back(static_cast<int>(rm.pos.size()));
    rm.pos.push_back(p);
    rm.kind.push_back(TopoNodeKind::kGuard);
    return SampleUse::kGuard;
  }
  if (num_seen != 2) return SampleUse::kUnused;
  const int g1 = std::min(seen[0], seen[1]);
  const int g2 = std::max(seen[0], seen[1]);
  const Path candidate = {rm.pos[g1], p, rm.pos[g2]};
  for (const Connector& c : rm.connectors) {
    if (c.g1 != g1 || c.g2 != g2) continue;
    const Path existing = {rm.pos[g1], rm.pos[c.node], rm.pos[g2]};
    if (!uvdEquivalent(candidate, existing, vis, connector_uvd)) continue;
    // UVD-redundant: the same homotopy class through these two guards; keep the shorter.
    if (polylineLength3(rm.pos[g1], p, rm.pos[g2]) <
        polylineLength3(rm.pos[g1], rm.pos[c.node], rm.pos[g2])) {
      rm.pos[c.node] = p;
      ++rm.connectors_replaced;
    }
    return SampleUse::kUnused;
  }
  rm.connectors.push_back({static_cast<int>(rm.pos.size()), g1, g2});
  rm.pos.push_back(p);
  rm.kind.push_back(TopoNodeKind::kConnector);
  return SampleUse::kConnector;
}

}  // namespace

Roadmap sampleRoadmap(const Vec3& start, const Vec3& goal, const map::Bounds& bounds,
                      const VisibilityChecker& vis, const map::DistanceField& field,
                      const TopoPrmOptions& o, Rng& rng) {
  Roadmap rm;
  rm.pos.reserve(static_cast<std::size_t>(o.max_samples) + 2);
  rm.kind.reserve(rm.pos.capacity());
  rm.pos.push_back(start);
  rm.kind.push_back(TopoNodeKind::kStart);
  rm.pos.push_back(goal);
  rm.kind.push_back(TopoNodeKind::kGoal);
  rm.guards = {kStartNode, kGoalNode};

  const SamplingBox box = makeSamplingBox(start, goal, o);
  const double max_guard_d2 = maxGuardDistanceSquared(start, goal, o);
  int idle = 0;  // consecutive draws that added no guard
  for (int s = 0; s < o.max_samples; ++s) {
    if (o.max_idle_samples > 0 && idle >= o.max_idle_samples) {
      rm.converged = true;
      break;
    }
    ++rm.samples_drawn;
    ++idle;
    // The argument evaluation order of this constructor is unspecified: keep the expression as
    // it is, or the draws land on other axes and every result changes.
    const Vec3 u(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    const Vec3 p = box.center + box.axes * u.cwiseProduct(box.half_extents);
    if (!bounds.contains(p) || !vis.free(p) || field.distance(p) < o.min_clearance_m) {
      ++rm.samples_rejected;
      continue;
    }
    if (connectSample(p, vis, max_guard_d2, o.connector_uvd, rm) == SampleUse::kGuard) idle = 0;
  }
  return rm;
}

PrunedGraph pruneDeadEnds(const Roadmap& rm, const Vec3& goal) {
  const std::size_t num_nodes = rm.pos.size();
  std::vector<int> degree(num_nodes, 0);
  PrunedGraph g;
  g.alive.assign(num_nodes, 1);
  std::vector<std::vector<int>> guard_connectors(num_nodes);
  for (std::size_t ci = 0; ci < rm.connectors.size(); ++ci) {
    const Connector& c = rm.connectors[ci];
    degree[c.node] = 2;
    ++degree[c.g1];
    ++degree[c.g2];
    guard_connectors[c.g1].push_back(static_cast<int>(ci));
    guard_connectors[c.g2].push_back(static_cast<int>(ci));
  }
  const auto removable = [](int node) { return node != kStartNode && node != kGoalNode; };
  std::vector<int> work;
  for (const int n : rm.guards) {
    if (removable(n) && degree[n] <= 1) work.push_back(n);
  }
  while (!work.empty()) {
    const int n = work.back();
    work.pop_back();
    if (!g.alive[n]) continue;
    g.alive[n] = 0;
    for (const int ci : guard_connectors[n]) {
      const Connector& c = rm.connectors[ci];
      if (!g.alive[c.node]) continue;
      g.alive[c.node] = 0;
      const int other = c.g1 == n ? c.g2 : c.g1;
      if (g.alive[other] && --degree[other] <= 1 && removable(other)) work.push_back(other);
    }
  }

  // Neighbours sorted by distance to the goal (then index) so that the capped DFS meets direct
  // paths first.
  g.adj.resize(num_nodes);
  for (const Connector& c : rm.connectors) {
    if (!g.alive[c.node] || !g.alive[c.g1] || !g.alive[c.g2]) continue;
    g.adj[c.node] = {c.g1, c.g2};
    g.adj[c.g1].push_back(c.node);
    g.adj[c.g2].push_back(c.node);
  }
  std::vector<double> to_goal(num_nodes);
  for (std::size_t i = 0; i < num_nodes; ++i) to_goal[i] = (rm.pos[i] - goal).squaredNorm();
  for (auto& list : g.adj) {
    std::sort(list.begin(), list.end(), [&](int a, int b) {
      return to_goal[a] != to_goal[b] ? to_goal[a] < to_goal[b] : a < b;
    });
  }
  return g;
}

TopoGraph exportGraph(const Roadmap& rm, const PrunedGraph& g) {
  TopoGraph out;
  std::vector<int> remap(rm.pos.size(), -1);
  for (std::size_t i = 0; i < rm.pos.size(); ++i) {
    if (!g.alive[i]) continue;
    remap[i] = static_cast<int>(out.positions.size());
    out.positions.push_back(rm.pos[i]);
    out.kinds.push_back(rm.kind[i]);
  }
  for (const Connector& c : rm.connectors) {
    if (!g.alive[c.node] || !g.alive[c.g1] || !g.alive[c.g2]) continue;
    out.edges.emplace_back(remap[c.g1], remap[c.node]);
    out.edges.emplace_back(remap[c.node], remap[c.g2]);
  }
  return out;
}

}  // namespace swarmplan::frontend::topo
