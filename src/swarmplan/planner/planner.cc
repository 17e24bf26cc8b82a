#include "swarmplan/planner/planner.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "swarmplan/common/check.h"
#include "swarmplan/frontend/path_utils.h"
#include "swarmplan/optim/trajectory_checks.h"
#include "swarmplan/traj/trajectory_distance.h"

namespace swarmplan::planner {

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess:
      return "success";
    case PlanStatus::kStartInCollision:
      return "start in collision";
    case PlanStatus::kGoalUnreachable:
      return "goal unreachable";
    case PlanStatus::kNoPath:
      return "no path";
    case PlanStatus::kOptimizationFailed:
      return "optimization failed";
    case PlanStatus::kCollidesWithObstacle:
      return "collides with obstacle";
    case PlanStatus::kCollidesWithPeer:
      return "collides with peer";
    case PlanStatus::kInvalidRequest:
      return "invalid request";
  }
  return "unknown";
}

Planner::Planner(PlannerOptions options, const map::OccupancyGrid* inflated,
                 const map::DistanceField* field, Clock clock)
    : options_(std::move(options)),
      inflated_(inflated),
      field_(field),
      clock_(std::move(clock)),
      topo_(options_.topo),
      astar_(options_.astar) {
  SP_CHECK(inflated_ != nullptr && field_ != nullptr, "planner needs an inflated grid and a field");
  SP_CHECK(options_.knot_span_s > 0.0, "knot_span_s = {} must be > 0", options_.knot_span_s);
  SP_CHECK(options_.nominal_speed_mps > 0.0, "nominal_speed_mps = {} must be > 0",
           options_.nominal_speed_mps);
  auto& cost = options_.optimizer.cost;
  cost.own_radius_m = options_.radius_m;
  cost.use_bounds = true;
  cost.bounds_min_m = inflated_->bounds().min;
  cost.bounds_max_m = inflated_->bounds().max;
  // Time reallocation must keep the agent's knot grid: the planner re-times with a lower
  // nominal speed instead of stretching dt.
  options_.optimizer.max_time_reallocations = 0;
  options_.optimizer.end_at_rest = true;
}

bool Planner::collidesWithPeers(const Path& path, const PlanRequest& req) const {
  const double length = pathLength(path);
  const double v = options_.nominal_speed_mps;
  const double duration = length / v;
  ArcLengthCursor cursor(path);
  for (double s = 0.0; s <= duration + 1e-9; s += options_.pure_step_s) {
    const Vec3 p = cursor.at(std::min(length, s * v));
    const double t = req.start_time_s + s;
    for (const auto& peer : req.peers) {
      const double sep = options_.radius_m + peer.radius_m + options_.safety_margin_m;
      if ((peer.traj.position(t) - p).squaredNorm() < sep * sep) return true;
    }
  }
  return false;
}

CandidateOutcome Planner::optimizeCandidate(const Path& path, const PlanRequest& req,
                                            int evaluation_budget) const {
  CandidateOutcome c;
  c.path = path;
  const double t_begin = now();
  optim::BsplineOptimizer optimizer(options_.optimizer);
  double speed = options_.nominal_speed_mps;
  for (int attempt = 0; attempt <= options_.max_speed_reductions; ++attempt) {
    if (attempt > 0 && c.evaluations >= evaluation_budget) {
      c.note += "; no slower retry: evaluation budget of the replan spent";
      break;
    }
    traj::PathFitOptions fit;
    fit.nominal_speed_mps = speed;
    fit.nominal_acceleration_mps2 = options_.nominal_accel_mps2;
    fit.knot_span_s = options_.knot_span_s;
    const traj::UniformBspline initial =
        traj::pathToBspline(path, req.start, req.start_time_s, fit);
    if (initial.numControlPoints() <= optim::BsplineOptimizer::kFixedControlPoints) {
      c.note = "path too short to optimize";
      break;
    }
    optim::OptimizeResult r = optimizer.optimize(initial, field_, req.peers, req.local_goal);
    c.optimized = true;
    c.cost = r.cost.total;
    c.trajectory = r.spline;
    c.evaluations += r.evaluations;
    c.note = fmt::format("{} ({} evals): {}", optim::toString(r.status), r.evaluations, r.reason);
    if (r.usable()) break;
    if (r.status != optim::OptimizeStatus::kInfeasible) break;
    speed *= options_.speed_reduction;
  }
  if (c.optimized && !c.trajectory.empty()) {
    const auto& co = options_.optimizer.cost;
    const auto limits =
        optim::checkLimits(c.trajectory, co.v_max_mps, co.a_max_mps2,
                           0.6 * options_.optimizer.limit_tolerance,  // finer sampling stays in 5 %
                           0.5 * options_.check_step_s);
    const map::DistanceField& check_field = check_field_ != nullptr ? *check_field_ : *field_;
    const double required =
        optim::relaxedClearance(options_.requiredClearanceM(), options_.floorClearanceM(),
                                check_field.distance(req.start.pos_m));
    const auto clear =
        optim::checkClearance(c.trajectory, check_field, required, options_.check_step_s);
    double min_peer = std::numeric_limits<double>::infinity();
    double min_sep_violation = std::numeric_limits<double>::infinity();
    for (const auto& peer : req.peers) {
      const double sep = options_.radius_m + peer.radius_m + options_.safety_margin_m;
      const double t_to = std::max(c.trajectory.endTime(), peer.traj.endTime());
      const double d =
          traj::minDistance(c.trajectory, peer.traj, req.start_time_s, t_to, options_.check_step_s);
      min_peer = std::min(min_peer, d);
      min_sep_violation = std::min(min_sep_violation, d - sep);
    }
    if (!limits.ok) {
      c.note += fmt::format("; CHECK: limits v {:.2f} a {:.2f}", limits.max_velocity_mps,
                            limits.max_acceleration_mps2);
    } else if (!clear.ok) {
      c.note += fmt::format("; CHECK: obstacle clearance {:.3f} m < {:.3f} m",
                            clear.min_clearance_m, required);
    } else if (min_sep_violation < 0.0) {
      c.note += fmt::format("; CHECK: peer distance {:.3f} m", min_peer);
    } else {
      c.feasible = true;
    }
  }
  c.optimize_ms = (now() - t_begin) * 1e3;
  return c;
}

PlanResult Planner::plan(const PlanRequest& req) {
  PlanResult result;
  const double t_start = now();
  auto finish = [&](PlanStatus status, std::string reason) {
    result.status = status;
    result.reason = std::move(reason);
    result.timing.total_ms = (now() - t_start) * 1e3;
    return result;
  };
  if (!req.start.pos_m.allFinite() || !req.start.vel_mps.allFinite() ||
      !req.start.acc_mps2.allFinite() || !req.local_goal.allFinite() ||
      !std::isfinite(req.start_time_s)) {
    return finish(PlanStatus::kInvalidRequest, "non-finite start state, goal or time");
  }
  // A local goal inside an (inflated) obstacle slides back towards the start until it is free.
  Vec3 goal = req.local_goal.cwiseMax(inflated_->bounds().min).cwiseMin(inflated_->bounds().max);
  const Vec3 back = req.start.pos_m - goal;
  const double back_len = back.norm();
  const double step = inflated_->resolution();
  double moved = 0.0;
  while (inflated_->occupiedAt(goal) && moved < back_len) {
    moved += step;
    goal = req.local_goal + back.normalized() * std::min(moved, back_len);
  }
  if (inflated_->occupiedAt(goal) && field_->distance(goal) < options_.radius_m) {
    return finish(PlanStatus::kGoalUnreachable,
                  "no free local goal between the start and the goal");
  }
  PlanRequest request = req;
  request.local_goal = goal;

  // Front end.
  const double t_front = now();
  std::vector<Path> paths;
  if ((goal - req.start.pos_m).norm() < 2.0 * step) {
    paths.push_back({req.start.pos_m, goal});
  } else {
    frontend::TopoResult topo = topo_.search(req.start.pos_m, goal, *inflated_, *field_, req.seed);
    result.topo_paths = static_cast<int>(topo.paths.size());
    if (topo.ok()) {
      paths = std::move(topo.paths);
    } else {
      // A goal in a pocket enclosed by inflated obstacles is unreachable: fall back to A*
      // towards goals stepped back along the line to the start.
      frontend::AStarResult a = astar_.search(req.start.pos_m, goal, *inflated_);
      for (int k = 1; k <= 4 && !a.ok() && k * options_.goal_backoff_m < back_len; ++k) {
        const Vec3 g = goal + back.normalized() * (k * options_.goal_backoff_m);
        if (inflated_->occupiedAt(g)) continue;
        a = astar_.search(req.start.pos_m, g, *inflated_);
        if (a.ok()) request.local_goal = g;
      }
      if (a.ok()) {
        a.path.front() = req.start.pos_m;
        paths.push_back(std::move(a.path));
        result.used_astar = true;
      } else if (topo.status == frontend::TopoStatus::kStartInCollision &&
                 field_->distance(req.start.pos_m) >= options_.radius_m) {
        // Inside the inflation margin but not touching: head straight for the goal.
        paths.push_back({req.start.pos_m, goal});
      } else {
        result.timing.frontend_ms = (now() - t_front) * 1e3;
        const PlanStatus s = topo.status == frontend::TopoStatus::kStartInCollision
                                 ? PlanStatus::kStartInCollision
                                 : PlanStatus::kNoPath;
        return finish(s, fmt::format("topo: {}; A*: {}", topo.reason, a.reason));
      }
    }
  }
  result.timing.frontend_ms = (now() - t_front) * 1e3;

  // Algorithm 1 (Pure): drop candidates that collide with peers, never all of them.
  const double t_prune = now();
  std::vector<bool> pruned(paths.size(), false);
  int kept = 0;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    pruned[i] = !request.peers.empty() && collidesWithPeers(paths[i], request);
    if (!pruned[i]) ++kept;
  }
  if (kept == 0) std::fill(pruned.begin(), pruned.end(), false);
  result.timing.prune_ms = (now() - t_prune) * 1e3;

  // Back end: one optimization per surviving candidate; lowest feasible cost wins.
  const double t_opt = now();
  double best = std::numeric_limits<double>::infinity();
  int peer_failures = 0, obstacle_failures = 0, feasible = 0, evaluations = 0;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const bool enough =
        options_.stop_after_feasible > 0 && feasible >= options_.stop_after_feasible;
    const bool spent =
        options_.max_evaluations_per_plan > 0 && evaluations >= options_.max_evaluations_per_plan;
    if (enough || spent) {
      CandidateOutcome c;
      c.path = paths[i];
      c.note = enough ? fmt::format("skipped: {} shorter candidates are feasible", feasible)
                      : fmt::format("skipped: evaluation budget spent ({} evals)", evaluations);
      result.candidates.push_back(std::move(c));
      continue;
    }
    if (pruned[i]) {
      CandidateOutcome c;
      c.path = paths[i];
      c.pruned_by_peers = true;
      c.note = "pruned by Algorithm 1 (collides with a peer at nominal speed)";
      result.candidates.push_back(std::move(c));
      continue;
    }
    const int budget = options_.max_evaluations_per_plan > 0
                           ? options_.max_evaluations_per_plan - evaluations
                           : std::numeric_limits<int>::max();
    CandidateOutcome c = optimizeCandidate(paths[i], request, budget);
    evaluations += c.evaluations;
    if (c.note.find("CHECK: peer") != std::string::npos) ++peer_failures;
    if (c.note.find("CHECK: obstacle") != std::string::npos) ++obstacle_failures;
    if (c.feasible) ++feasible;
    if (c.feasible && c.cost < best) {
      best = c.cost;
      result.chosen = static_cast<int>(result.candidates.size());
    }
    result.candidates.push_back(std::move(c));
  }
  result.timing.optimize_ms = (now() - t_opt) * 1e3;
  if (result.chosen < 0) {
    std::string why;
    for (const auto& c : result.candidates) why += (why.empty() ? "" : " | ") + c.note;
    const PlanStatus s = peer_failures > 0       ? PlanStatus::kCollidesWithPeer
                         : obstacle_failures > 0 ? PlanStatus::kCollidesWithObstacle
                                                 : PlanStatus::kOptimizationFailed;
    return finish(s, why);
  }
  result.trajectory = result.candidates[static_cast<std::size_t>(result.chosen)].trajectory;
  return finish(PlanStatus::kSuccess,
                result.candidates[static_cast<std::size_t>(result.chosen)].note);
}

}  // namespace swarmplan::planner
