// Candidate source waiting (planner_stages.h).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "swarmplan/frontend/path_utils.h"
#include "swarmplan/map/raycast.h"
#include "swarmplan/planner/planner_stages.h"
#include "swarmplan/traj/trajectory_distance.h"

namespace swarmplan::planner {

std::optional<Path> waitingPath(const StageContext& ctx, const traj::UniformBspline& failed,
                                double conflict_t_s, const PlanRequest& req) {
  const auto& cost = ctx.options.optimizer.cost;
  const double t0 = req.start_time_s;
  const double sample_s = 0.05;
  const Vec3& start = req.start.pos_m;
  // The stops to try, latest first: free in the inflated grid, back from the conflict until one
  // lies closer than waiting_min_ahead_m to the start.
  std::vector<std::pair<double, Vec3>> stops;  // (t_s, s = failed(t_s))
  for (double t_s = conflict_t_s; t_s > t0; t_s -= 2.0 * sample_s) {
    const Vec3 s = failed.position(t_s);
    if ((s - start).norm() < ctx.options.waiting_min_ahead_m) break;
    if (ctx.inflated.bounds().contains(s) && !ctx.inflated.occupiedAt(s))
      stops.emplace_back(t_s, s);
  }
  // A stop no nearer the goal than where the committed trajectory already rests gains nothing.
  const auto gains = [&](const Vec3& s) {
    if (!req.committed_rest) return true;
    const Vec3& target = req.goal ? *req.goal : req.local_goal;
    return (s - target).norm() <=
           (*req.committed_rest - target).norm() - ctx.options.waiting_min_gain_m;
  };
  // Without a stop that gains, the peers need not be sampled.
  if (std::none_of(stops.begin(), stops.end(), [&](const auto& st) { return gains(st.second); }))
    return std::nullopt;
  // Every peer sampled from the start until its trajectory ends, with its threshold C_k in J_w's
  // metric (eq. 7: E = diag(1, 1, 1/c)), relaxed to its distance at the start (minus ε) when it
  // is already closer, as J_w relaxes it (never below the hard separation).
  struct Sampled {
    std::vector<std::pair<double, Vec3>> at;  // (time, position)
    double c2;                                // C_k^2
  };
  const Vec3 e(1.0, 1.0, 1.0 / cost.ellipsoid_c);
  const auto dist2 = [&e](const Vec3& a, const Vec3& b) {
    return (a - b).cwiseProduct(a - b).dot(e);
  };
  std::vector<Sampled> peers;
  peers.reserve(req.peers.size());
  for (const auto& peer : req.peers) {
    Sampled sp;
    const double c = cost.swarmClearance(peer.radius_m);
    const double hard = ctx.options.radius_m + peer.radius_m + ctx.options.safety_margin_m;
    const double d0 = std::sqrt(dist2(req.start.pos_m, peer.traj.position(t0)));
    const double ck = d0 < c ? std::max(hard, d0 - cost.swarm_relax_epsilon_m) : c;
    sp.c2 = ck * ck;
    for (double t = t0; t < peer.traj.endTime() + sample_s; t += sample_s) {
      const double tc = std::min(t, peer.traj.endTime());
      sp.at.emplace_back(tc, peer.traj.position(tc));
    }
    if (sp.at.empty()) sp.at.emplace_back(t0, peer.traj.position(peer.traj.endTime()));
    peers.push_back(std::move(sp));
  }
  // A stop point s = failed(t_s) is clear when every peer keeps C_k from s from t_s on (the drone
  // reaches s no earlier than t_s and rests there).
  const auto clear = [&](const Vec3& s, double t_s) {
    for (const Sampled& sp : peers) {
      for (const auto& [t, p] : sp.at) {
        if (t + sample_s < t_s) continue;
        if (dist2(s, p) < sp.c2) return false;
      }
    }
    return true;
  };
  for (const auto& [t_s, s] : stops) {
    if (!clear(s, t_s)) continue;
    // The furthest clear stop decides: when it gains nothing, the earlier ones gain still less.
    if (!gains(s)) return std::nullopt;
    // The way there: the failed trajectory's own points (it is clear of obstacles as far as
    // the CHECK let it come), every 0.25 s.
    Path path{start};
    for (double t = t0 + 0.25; t < t_s; t += 0.25) path.push_back(failed.position(t));
    path.push_back(s);
    return path;
  }
  return std::nullopt;
}

}  // namespace swarmplan::planner
