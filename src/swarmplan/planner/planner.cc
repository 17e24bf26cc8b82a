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

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool finiteRequest(const PlanRequest& req) {
  return req.start.pos_m.allFinite() && req.start.vel_mps.allFinite() &&
         req.start.acc_mps2.allFinite() && req.local_goal.allFinite() &&
         std::isfinite(req.start_time_s);
}

/// A candidate the back end did not optimize (skipped or pruned), with its explanation.
CandidateOutcome notOptimized(Path path, CandidateVerdict verdict, int feasible, int evaluations) {
  CandidateOutcome c;
  c.path = std::move(path);
  c.verdict = verdict;
  switch (verdict) {
    case CandidateVerdict::kSkippedEnoughFeasible:
      c.note = fmt::format("skipped: {} shorter candidates are feasible", feasible);
      break;
    case CandidateVerdict::kSkippedBudget:
      c.note = fmt::format("skipped: evaluation budget spent ({} evals)", evaluations);
      break;
    default:
      c.note = "pruned by Algorithm 1 (collides with a peer at nominal speed)";
      break;
  }
  return c;
}

/// The notes of every candidate, " | "-separated: the reason of a failed replan.
std::string joinedNotes(const std::vector<CandidateOutcome>& candidates) {
  std::string why;
  for (const auto& c : candidates) why += (why.empty() ? "" : " | ") + c.note;
  return why;
}

}  // namespace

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

PlanResult Planner::plan(const PlanRequest& req) {
  PlanResult result;
  const double t_start = now();
  auto finish = [&](PlanStatus status, std::string reason) {
    result.status = status;
    result.reason = std::move(reason);
    result.timing.total_ms = (now() - t_start) * 1e3;
    return result;
  };
  if (!finiteRequest(req)) {
    return finish(PlanStatus::kInvalidRequest, "non-finite start state, goal or time");
  }
  const std::optional<LocalGoal> goal = clampLocalGoal(req);
  if (!goal) {
    return finish(PlanStatus::kGoalUnreachable,
                  "no free local goal between the start and the goal");
  }

  const double t_front = now();
  FrontEnd front = runFrontEnd(req, *goal);
  result.topo_paths = front.topo_paths;
  result.used_astar = front.used_astar;
  result.timing.frontend_ms = (now() - t_front) * 1e3;
  if (front.failure != PlanStatus::kSuccess) return finish(front.failure, std::move(front.reason));
  PlanRequest request = req;
  request.local_goal = front.local_goal;

  const double t_prune = now();
  const std::vector<bool> pruned = prunePaths(front.paths, request);
  result.timing.prune_ms = (now() - t_prune) * 1e3;

  const double t_opt = now();
  result.candidates = optimizeCandidates(std::move(front.paths), pruned, request);
  result.chosen = chooseResult(result.candidates);
  result.timing.optimize_ms = (now() - t_opt) * 1e3;
  if (result.chosen < 0) {
    return finish(failureStatus(verdicts(result)), joinedNotes(result.candidates));
  }
  const CandidateOutcome& chosen = result.candidates[static_cast<std::size_t>(result.chosen)];
  result.trajectory = chosen.trajectory;
  return finish(PlanStatus::kSuccess, chosen.note);
}

std::optional<Planner::LocalGoal> Planner::clampLocalGoal(const PlanRequest& req) const {
  // A local goal inside an (inflated) obstacle slides back towards the start until it is free.
  // (The slide starts from the requested goal, the direction from the clamped one.)
  LocalGoal g;
  g.goal = req.local_goal.cwiseMax(inflated_->bounds().min).cwiseMin(inflated_->bounds().max);
  g.back = req.start.pos_m - g.goal;
  g.back_len = g.back.norm();
  const double step = inflated_->resolution();
  double moved = 0.0;
  while (inflated_->occupiedAt(g.goal) && moved < g.back_len) {
    moved += step;
    g.goal = req.local_goal + g.back.normalized() * std::min(moved, g.back_len);
  }
  if (inflated_->occupiedAt(g.goal) && field_->distance(g.goal) < options_.radius_m) {
    return std::nullopt;
  }
  return g;
}

Planner::FrontEnd Planner::runFrontEnd(const PlanRequest& req, const LocalGoal& goal) const {
  FrontEnd front;
  front.local_goal = goal.goal;
  const Vec3& start = req.start.pos_m;
  if ((goal.goal - start).norm() < 2.0 * inflated_->resolution()) {
    front.paths.push_back({start, goal.goal});
    return front;
  }
  frontend::TopoResult topo = topo_.search(start, goal.goal, *inflated_, *field_, req.seed);
  front.topo_paths = static_cast<int>(topo.paths.size());
  if (topo.ok()) {
    front.paths = std::move(topo.paths);
    return front;
  }
  AStarFallback a = astarFallback(start, goal);
  if (a.result.ok()) {
    a.result.path.front() = start;
    front.paths.push_back(std::move(a.result.path));
    front.local_goal = a.goal;
    front.used_astar = true;
  } else if (topo.status == frontend::TopoStatus::kStartInCollision &&
             field_->distance(start) >= options_.radius_m) {
    // Inside the inflation margin but not touching: head straight for the goal.
    front.paths.push_back({start, goal.goal});
  } else {
    front.failure = topo.status == frontend::TopoStatus::kStartInCollision
                        ? PlanStatus::kStartInCollision
                        : PlanStatus::kNoPath;
    front.reason = fmt::format("topo: {}; A*: {}", topo.reason, a.result.reason);
  }
  return front;
}

Planner::AStarFallback Planner::astarFallback(const Vec3& start, const LocalGoal& goal) const {
  // A goal in a pocket enclosed by inflated obstacles is unreachable: fall back to A* towards
  // goals stepped back along the line to the start.
  AStarFallback a{astar_.search(start, goal.goal, *inflated_), goal.goal};
  for (int k = 1; k <= 4 && !a.result.ok() && k * options_.goal_backoff_m < goal.back_len; ++k) {
    const Vec3 g = goal.goal + goal.back.normalized() * (k * options_.goal_backoff_m);
    if (inflated_->occupiedAt(g)) continue;
    a.result = astar_.search(start, g, *inflated_);
    if (a.result.ok()) a.goal = g;
  }
  return a;
}

std::vector<bool> Planner::prunePaths(const std::vector<Path>& paths,
                                      const PlanRequest& req) const {
  // Algorithm 1 (Pure): drop candidates that collide with peers, never all of them.
  std::vector<bool> pruned(paths.size(), false);
  int kept = 0;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    pruned[i] = !req.peers.empty() && collidesWithPeers(paths[i], req);
    if (!pruned[i]) ++kept;
  }
  if (kept == 0) std::fill(pruned.begin(), pruned.end(), false);
  return pruned;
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

std::vector<CandidateOutcome> Planner::optimizeCandidates(std::vector<Path> paths,
                                                          const std::vector<bool>& pruned,
                                                          const PlanRequest& req) const {
  // Back end: one optimization per surviving candidate, shortest first, until
  // stop_after_feasible are feasible or the evaluation budget is spent.
  std::vector<CandidateOutcome> out;
  out.reserve(paths.size());
  int feasible = 0, evaluations = 0;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const bool enough =
        options_.stop_after_feasible > 0 && feasible >= options_.stop_after_feasible;
    const bool spent =
        options_.max_evaluations_per_plan > 0 && evaluations >= options_.max_evaluations_per_plan;
    if (enough || spent || pruned[i]) {
      const CandidateVerdict v = enough  ? CandidateVerdict::kSkippedEnoughFeasible
                                 : spent ? CandidateVerdict::kSkippedBudget
                                         : CandidateVerdict::kPrunedByPeers;
      out.push_back(notOptimized(std::move(paths[i]), v, feasible, evaluations));
      continue;
    }
    const int budget = options_.max_evaluations_per_plan > 0
                           ? options_.max_evaluations_per_plan - evaluations
                           : std::numeric_limits<int>::max();
    CandidateOutcome c = optimizeCandidate(std::move(paths[i]), req, budget);
    evaluations += c.evaluations;
    if (c.feasible()) ++feasible;
    out.push_back(std::move(c));
  }
  return out;
}

int Planner::chooseResult(const std::vector<CandidateOutcome>& candidates) {
  double best = kInf;
  int chosen = -1;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (candidates[i].feasible() && candidates[i].cost < best) {
      best = candidates[i].cost;
      chosen = static_cast<int>(i);
    }
  }
  return chosen;
}

CandidateOutcome Planner::optimizeCandidate(Path path, const PlanRequest& req,
                                            int evaluation_budget) const {
  const double t_begin = now();
  CandidateOutcome c = optimizeWithRetries(path, req, evaluation_budget);
  c.path = std::move(path);
  if (c.verdict == CandidateVerdict::kOptimizerFailed && !c.trajectory.empty()) {
    CheckVerdict checked = check(c.trajectory, req);
    c.verdict = checked.verdict;
    c.note += checked.note;
  }
  c.optimize_ms = (now() - t_begin) * 1e3;
  return c;
}

CandidateOutcome Planner::optimizeWithRetries(const Path& path, const PlanRequest& req,
                                              int evaluation_budget) const {
  CandidateOutcome c;
  c.verdict = CandidateVerdict::kPathTooShort;  // until the optimizer runs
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
    // Minimizes J = λs·J_s + λc·J_c + λd·J_d + λw·J_w (eq. 5), J_w against the peers (eq. 6-7).
    optim::OptimizeResult r = optimizer.optimize(initial, field_, req.peers, req.local_goal);
    c.verdict = CandidateVerdict::kOptimizerFailed;  // until the CHECK says otherwise
    c.cost = r.cost.total;
    c.trajectory = r.spline;
    c.evaluations += r.evaluations;
    c.note = fmt::format("{} ({} evals): {}", optim::toString(r.status), r.evaluations, r.reason);
    if (r.usable()) break;
    if (r.status != optim::OptimizeStatus::kInfeasible) break;
    speed *= options_.speed_reduction;
  }
  return c;
}

Planner::CheckVerdict Planner::check(const traj::UniformBspline& trajectory,
                                     const PlanRequest& req) const {
  const auto& co = options_.optimizer.cost;
  const auto limits =
      optim::checkLimits(trajectory, co.v_max_mps, co.a_max_mps2,
                         0.6 * options_.optimizer.limit_tolerance,  // finer sampling stays in 5 %
                         0.5 * options_.check_step_s);
  if (!limits.ok) {
    return {CandidateVerdict::kLimits,
            fmt::format("; CHECK: limits v {:.2f} a {:.2f}", limits.max_velocity_mps,
                        limits.max_acceleration_mps2)};
  }
  const map::DistanceField& check_field = check_field_ != nullptr ? *check_field_ : *field_;
  const double required =
      optim::relaxedClearance(options_.requiredClearanceM(), options_.floorClearanceM(),
                              check_field.distance(req.start.pos_m));
  const auto clear =
      optim::checkClearance(trajectory, check_field, required, options_.check_step_s);
  if (!clear.ok) {
    return {CandidateVerdict::kObstacle,
            fmt::format("; CHECK: obstacle clearance {:.3f} m < {:.3f} m", clear.min_clearance_m,
                        required)};
  }
  // Peers: d >= r_i + r_k + margin from the start time to the later of the two ends.
  double min_peer = kInf;
  double min_sep_violation = kInf;
  for (const auto& peer : req.peers) {
    const double sep = options_.radius_m + peer.radius_m + options_.safety_margin_m;
    const double t_to = std::max(trajectory.endTime(), peer.traj.endTime());
    const double d =
        traj::minDistance(trajectory, peer.traj, req.start_time_s, t_to, options_.check_step_s);
    min_peer = std::min(min_peer, d);
    min_sep_violation = std::min(min_sep_violation, d - sep);
  }
  if (min_sep_violation < 0.0) {
    return {CandidateVerdict::kPeer, fmt::format("; CHECK: peer distance {:.3f} m", min_peer)};
  }
  return {};
}

}  // namespace swarmplan::planner
