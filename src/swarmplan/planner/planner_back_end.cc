// The back end of Planner::plan (planner.h): one optimization per surviving candidate, shortest
// first (eq. 5-7, retried slower while infeasible), the CHECK of each result and the choice of
// the lowest feasible cost.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "swarmplan/map/raycast.h"
#include "swarmplan/optim/trajectory_checks.h"
#include "swarmplan/planner/planner.h"
#include "swarmplan/planner/solve_schedule.h"
#include "swarmplan/traj/trajectory_distance.h"

namespace swarmplan::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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

}  // namespace

std::vector<CandidateOutcome> Planner::optimizeCandidates(std::vector<Path> paths,
                                                          const std::vector<bool>& meets,
                                                          const PlanRequest& req,
                                                          const CandidateOutcome* known) const {
  // Back end: one optimization per surviving candidate, shortest first, until
  // stop_after_feasible are feasible or the evaluation budget is spent. Algorithm 1 (Pure) drops
  // the candidates that meet a peer, never all of them.
  const bool all_meet = std::all_of(meets.begin(), meets.end(), [](bool m) { return m; });
  std::vector<CandidateOutcome> out;
  out.reserve(paths.size());
  int feasible = 0, evaluations = 0;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const bool enough =
        options_.stop_after_feasible > 0 && feasible >= options_.stop_after_feasible;
    const bool spent = remainingBudget(evaluations) <= 0;
    const bool pruned = meets[i] && !all_meet;
    if (enough || spent || pruned) {
      const CandidateVerdict v = enough  ? CandidateVerdict::kSkippedEnoughFeasible
                                 : spent ? CandidateVerdict::kSkippedBudget
                                         : CandidateVerdict::kPrunedByPeers;
      out.push_back(notOptimized(std::move(paths[i]), v, feasible, evaluations));
      continue;
    }
    const int budget = remainingBudget(evaluations);
    // The lazy front end's straight candidate is not optimized twice (same path, same request).
    const bool reuse = known != nullptr && paths[i] == known->path;
    CandidateOutcome c =
        reuse ? *known : optimizeCandidate(std::move(paths[i]), req, budget, meets[i]);
    evaluations += c.evaluations;
    if (c.feasible()) ++feasible;
    out.push_back(std::move(c));
  }
  // Nothing feasible: the sources peer_detours and waiting start from the first optimized
  // candidate's earliest conflict; waiting also from its first sample in space the drone has not
  // observed (a turn round a corner it has not seen behind: it comes to rest where it can look).
  const auto first = std::find_if(out.begin(), out.end(), [](const CandidateOutcome& c) {
    return c.optimized() && !c.trajectory.empty();
  });
  const bool detours = options_.pipeline.has(CandidateSource::kPeerDetours);
  const bool waiting = options_.pipeline.has(CandidateSource::kWaiting);
  if (feasible > 0 || first == out.end() || !(detours || waiting)) return out;
  // An index, not the iterator: the candidates below are appended to `out`.
  const auto first_i = static_cast<std::size_t>(first - out.begin());
  const std::optional<PeerConflict> conflict =
      earliestPeerConflict(context(), first->trajectory, req);
  // (with obstacle_margin_m to spare: the optimized stop may end a little past the point aimed at,
  // as J_w's C spares the peers' separation)
  const std::optional<double> unobserved =
      firstUnobservedTime(first->trajectory, req, options_.obstacle_margin_m);
  if (!conflict && !unobserved) return out;
  // Source peer_detours: pass the conflicting peer on either side, with what is left of the budget.
  if (detours && conflict) {
    for (Path& detour : peerDetours(context(), out[first_i].trajectory, *conflict, req)) {
      const int budget = remainingBudget(evaluations);
      if (budget <= 0) {
        out.push_back(
            notOptimized(std::move(detour), CandidateVerdict::kSkippedBudget, 0, evaluations));
        continue;
      }
      const bool meets_peer = meetsPeer(detour, req);
      CandidateOutcome c = optimizeCandidate(std::move(detour), req, budget, meets_peer);
      evaluations += c.evaluations;
      const bool ok = c.feasible();
      if (ok) ++feasible;
      out.push_back(std::move(c));
      if (ok) break;
    }
  }
  // Source waiting: still nothing feasible: come to rest along the first candidate's way, short of
  // its earliest conflict.
  if (feasible == 0 && waiting) {
    const double t_conflict =
        std::min(conflict ? conflict->t_s : kInf, unobserved.value_or(kInf));
    if (std::optional<Path> wait =
            waitingPath(context(), out[first_i].trajectory, t_conflict, req)) {
      PlanRequest stop = req;
      stop.local_goal = wait->back();
      const int budget = std::max(remainingBudget(evaluations), options_.waiting_evaluations);
      const bool meets_peer = meetsPeer(*wait, stop);
      CandidateOutcome c = optimizeCandidate(std::move(*wait), stop, budget, meets_peer);
      c.waiting = true;
      c.note = "waiting plan: " + c.note;
      out.push_back(std::move(c));
    }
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
                                            int evaluation_budget, bool meets_peer) const {
  const double t_begin = now();
  SolveSchedule schedule{.steps = options_.pipeline.solve,
                         .retime_factor = options_.retime_factor,
                         .nominal_speed_mps = options_.nominalSpeedMps(),
                         .mu = options_.optimizer.smoothness_preconditioner_mu,
                         .meets_peer = meets_peer,
                         .evaluation_budget = evaluation_budget};
  // Aim rule pin_goal: a plan to the final goal from near it ends at rest exactly there.
  optim::OptimizerOptions oo = options_.optimizer;
  oo.end_fixed = pinsGoal(options_, req);
  SolveCallbacks callbacks{
      .solve =
          [&](double mu, double speed) {
            oo.smoothness_preconditioner_mu = mu;
            return solveOnce(path, req, oo, speed);
          },
      .within_limits = [&](const traj::UniformBspline& t) { return limitsCheck(t).ok; },
      .check = [&](const traj::UniformBspline& t) { return check(t, req); }};
  CandidateOutcome c = runSolveSchedule(schedule, callbacks);
  c.path = std::move(path);
  c.optimize_ms = (now() - t_begin) * 1e3;
  return c;
}

SolveAttempt Planner::solveOnce(const Path& path, const PlanRequest& req,
                                const optim::OptimizerOptions& options, double speed_mps) const {
  SolveAttempt a;
  traj::PathFitOptions fit;
  fit.nominal_speed_mps = speed_mps;
  fit.nominal_acceleration_mps2 = options_.nominalAccelMps2();
  fit.knot_span_s = options_.knot_span_s;
  const traj::UniformBspline initial = traj::pathToBspline(path, req.start, req.start_time_s, fit);
  if (initial.numControlPoints() <= optim::BsplineOptimizer::kFixedControlPoints) {
    a.too_short = true;
    return a;
  }
  optim::BsplineOptimizer optimizer(options);
  // Minimizes J = λs·J_s + λc·J_c + λd·J_d + λw·J_w (eq. 5), J_w against the peers (eq. 6-7).
  optim::OptimizeResult r = optimizer.optimize(initial, field_, req.peers, req.local_goal);
  a.usable = r.usable();
  a.infeasible = r.status == optim::OptimizeStatus::kInfeasible;
  a.cost = r.cost.total;
  a.evaluations = r.evaluations;
  a.note = fmt::format("{} ({} evals): {}", optim::toString(r.status), r.evaluations, r.reason);
  a.trajectory = std::move(r.spline);
  return a;
}

optim::LimitsReport Planner::limitsCheck(const traj::UniformBspline& trajectory) const {
  const auto& co = options_.optimizer.cost;
  return optim::checkLimits(
      trajectory, co.v_max_mps, co.a_max_mps2,
      0.6 * options_.optimizer.limit_tolerance,  // finer sampling stays in 5 %
      0.5 * options_.check_step_s);
}

optim::ClearanceRule Planner::unobservedRule(const PlanRequest& req, double t0_s) const {
  // Unobserved voxels count whole: no map error (PlannerOptions::knownClearanceM). Only never
  // deeper from a start already closer (unobserved space shrinks as the drone looks, it does not
  // grow around it as a map can): no escape.
  return {options_.knownClearanceM(), options_.knownFloorClearanceM(),
          known_field_->distance(req.start.pos_m), 0.0, t0_s};
}

std::optional<double> Planner::firstUnobservedTime(const traj::UniformBspline& trajectory,
                                                   const PlanRequest& req, double extra_m) const {
  if (known_field_ == nullptr || options_.known_window_s <= 0.0) return std::nullopt;
  const optim::ClearanceRule rule = unobservedRule(req, trajectory.startTime());
  for (double t = trajectory.startTime();; t += options_.check_step_s) {
    const double at = std::min(t, trajectory.endTime());
    if (known_field_->distance(trajectory.position(at)) < rule.at(at) + extra_m) return at;
    if (at >= trajectory.endTime()) return std::nullopt;
  }
}

CheckVerdict Planner::check(const traj::UniformBspline& trajectory, const PlanRequest& req) const {
  const auto limits = limitsCheck(trajectory);
  if (!limits.ok) {
    return {CandidateVerdict::kLimits,
            fmt::format("; CHECK: limits v {:.2f} a {:.2f}", limits.max_velocity_mps,
                        limits.max_acceleration_mps2)};
  }
  const map::DistanceField& check_field = check_field_ != nullptr ? *check_field_ : *field_;
  // Obstacles: from a start too close, get back out (the escape rule).
  const optim::ClearanceRule obstacles{options_.requiredClearanceM(), options_.floorClearanceM(),
                                       check_field.distance(req.start.pos_m),
                                       options_.escape_accel_mps2, trajectory.startTime()};
  const auto clear = optim::checkClearance(trajectory, check_field, obstacles,
                                           options_.check_step_s, trajectory.startTime(),
                                           trajectory.endTime());
  if (!clear.ok) {
    return {CandidateVerdict::kObstacle,
            fmt::format("; CHECK: obstacle clearance {:.3f} m < {:.3f} m", clear.min_clearance_m,
                        clear.required_m)};
  }
  if (known_field_ != nullptr && options_.known_window_s > 0.0) {
    const auto known = optim::checkClearance(
        trajectory, *known_field_, unobservedRule(req, trajectory.startTime()),
        options_.check_step_s, trajectory.startTime(),
        trajectory.startTime() + options_.known_window_s);
    if (!known.ok) {
      return {CandidateVerdict::kObstacle,
              fmt::format("; CHECK: observed-space clearance {:.3f} m < {:.3f} m at t {:.2f} s",
                          known.min_clearance_m, known.required_m, known.time_s)};
    }
  }
  // The map: no sample farther outside its bounds than the start (a trajectory never leaves it;
  // from a start outside it, it does not go farther out).
  // `outside` is convex and the curve lies in its control points' hull, so when no control point
  // is farther out the samples are not either (most trajectories: no sampling).
  const auto& bounds = inflated_->bounds();
  const double allowed_out = bounds.outside(req.start.pos_m) + 1e-6;
  const Eigen::Matrix3Xd& q = trajectory.controlPoints();
  bool hull_inside = true;
  for (Eigen::Index i = 0; i < q.cols() && hull_inside; ++i) {
    hull_inside = bounds.outside(q.col(i)) <= allowed_out;
  }
  for (double t = trajectory.startTime(); !hull_inside && t <= trajectory.endTime() + 1e-9;
       t += options_.check_step_s) {
    const double out = bounds.outside(trajectory.position(std::min(t, trajectory.endTime())));
    if (out > allowed_out) {
      return {CandidateVerdict::kObstacle,
              fmt::format("; CHECK: leaves the map by {:.3f} m at t {:.2f} s", out, t)};
    }
  }
  // Peers: d >= r_i + r_k + margin from the start time to the later of the two ends; a peer
  // already closer at the start must not come closer than it is, never below the bodies'
  // touching (the obstacles' relaxedClearance rule; with a tracking bound b, two planned radii
  // touch 2b before the bodies do: two drones a brake left that close can still part).
  // The test stops at a peer's first sample closer than its separation (most peers have none,
  // and firstConflictTime skips the samples whose segments are too far apart); only a rejected
  // trajectory pays for the closest distance over all peers, which its note reports.
  const auto separation = [&](const traj::PeerTrajectory& peer) {
    const double touching = options_.radius_m + peer.radius_m;
    const double d_start =
        (trajectory.position(req.start_time_s) - peer.traj.position(req.start_time_s)).norm();
    return optim::relaxedClearance(touching + options_.safety_margin_m,
                                   options_.floorSeparationM(peer.radius_m), d_start);
  };
  const bool violated = std::any_of(req.peers.begin(), req.peers.end(), [&](const auto& peer) {
    return traj::conflicts(trajectory, peer.traj, req.start_time_s, separation(peer),
                           options_.check_step_s);
  });
  if (!violated) return {};
  double min_peer = kInf;
  for (const auto& peer : req.peers) {
    const double t_to = std::max(trajectory.endTime(), peer.traj.endTime());
    min_peer = std::min(min_peer, traj::minDistance(trajectory, peer.traj, req.start_time_s, t_to,
                                                    options_.check_step_s));
  }
  return {CandidateVerdict::kPeer, fmt::format("; CHECK: peer distance {:.3f} m", min_peer)};
}

}  // namespace swarmplan::planner
