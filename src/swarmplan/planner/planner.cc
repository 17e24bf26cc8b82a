// Planner::plan (planner.h) as its stages, and the first ones: the local goal, the front end
// (Topo-PRM, A* fallback) and Algorithm 1. The back end is in planner_back_end.cc.
#include "swarmplan/planner/planner.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "swarmplan/common/check.h"
#include "swarmplan/frontend/path_utils.h"
#include "swarmplan/map/raycast.h"

namespace swarmplan::planner {
namespace {

bool finiteRequest(const PlanRequest& req) {
  return req.start.pos_m.allFinite() && req.start.vel_mps.allFinite() &&
         req.start.acc_mps2.allFinite() && req.local_goal.allFinite() &&
         std::isfinite(req.start_time_s);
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
  SP_CHECK(options_.nominalSpeedMps() > 0.0, "nominal speed {} m/s must be > 0",
           options_.nominalSpeedMps());
  auto& cost = options_.optimizer.cost;
  cost.own_radius_m = options_.radius_m;
  cost.swarm_hard_margin_m = options_.safety_margin_m;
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
  const std::optional<LocalGoal> goal = clampLocalGoal(req, aimAt(req));
  if (!goal) {
    return finish(PlanStatus::kGoalUnreachable,
                  "no free local goal between the start and the goal");
  }

  // Lazy front end: a straight way to the local goal is the shortest candidate, so it is the
  // first one the back end would optimize; when it survives Algorithm 1 and is feasible, the
  // roadmap's other candidates would all be skipped.
  std::optional<CandidateOutcome> straight;
  if (lazyStraightApplies(req, goal->goal)) {
    PlanRequest request = req;
    request.local_goal = goal->goal;
    const double t_opt = now();
    // lazyStraightApplies: the straight way meets no peer.
    straight = optimizeCandidate(Path{req.start.pos_m, goal->goal}, request, remainingBudget(0),
                                 /*meets_peer=*/false);
    result.timing.optimize_ms = (now() - t_opt) * 1e3;
    if (straight->feasible()) {
      result.candidates.push_back(std::move(*straight));
      result.chosen = 0;
      result.trajectory = result.candidates.front().trajectory;
      return finish(PlanStatus::kSuccess, result.candidates.front().note);
    }
  }

  const double t_front = now();
  FrontEnd front = runFrontEnd(req, *goal);
  result.topo_paths = front.topo_paths;
  result.used_astar = front.used_astar;
  result.timing.frontend_ms = (now() - t_front) * 1e3;
  if (front.failure != PlanStatus::kSuccess) return finish(front.failure, std::move(front.reason));
  addCommittedWay(req, &front);
  PlanRequest request = req;
  request.local_goal = front.local_goal;

  const double t_prune = now();
  const std::vector<bool> meets = meetPeers(front.paths, request);
  result.timing.prune_ms = (now() - t_prune) * 1e3;

  const double t_opt = now();
  result.candidates =
      optimizeCandidates(std::move(front.paths), meets, request, straight ? &*straight : nullptr);
  result.chosen = chooseResult(result.candidates);
  result.timing.optimize_ms += (now() - t_opt) * 1e3;
  if (result.chosen < 0) {
    return finish(failureStatus(verdicts(result)), joinedNotes(result.candidates));
  }
  const CandidateOutcome& chosen = result.candidates[static_cast<std::size_t>(result.chosen)];
  result.trajectory = chosen.trajectory;
  result.waiting = chosen.waiting;
  return finish(PlanStatus::kSuccess, chosen.note);
}

bool Planner::lazyStraightApplies(const PlanRequest& req, const Vec3& goal) const {
  if (!options_.pipeline.has(CandidateSource::kStraight) || options_.stop_after_feasible != 1)
    return false;
  const Vec3& start = req.start.pos_m;
  // runFrontEnd's own single-path case, and a start the front end would not accept as is.
  if ((goal - start).norm() < 2.0 * inflated_->resolution()) return false;
  if (inflated_->occupiedAt(start) || !map::lineOfSight(*inflated_, start, goal)) return false;
  return !meetsPeer(Path{start, goal}, req);
}

Vec3 Planner::aimPoint(const PlanRequest& req) {
  if (!options_.pipeline.has(AimRule::kGuide) || !req.goal || !req.goal->allFinite())
    return req.local_goal;
  constexpr std::size_t kRoutesKept = 32;
  auto guide = std::find_if(guides_.begin(), guides_.end(), [&](const GuidePath& g) {
    return (g.goal() - *req.goal).norm() <= 1e-9;
  });
  if (guide == guides_.end()) {
    if (guides_.size() >= kRoutesKept) guides_.erase(guides_.begin());
    guide = guides_.emplace(guides_.end(), options_.guide);
  }
  const std::optional<Vec3> aim =
      guide->localGoal(req.start.pos_m, *req.goal, req.horizon_m, *inflated_);
  return aim.value_or(req.local_goal);
}

std::optional<Planner::LocalGoal> Planner::clampLocalGoal(const PlanRequest& req,
                                                          const Vec3& aim) const {
  // A local goal inside an (inflated) obstacle slides back towards the start until it is free.
  // (The slide starts from the requested goal, the direction from the clamped one.)
  LocalGoal g;
  g.goal = aim.cwiseMax(inflated_->bounds().min).cwiseMin(inflated_->bounds().max);
  g.back = req.start.pos_m - g.goal;
  g.back_len = g.back.norm();
  const double step = inflated_->resolution();
  double moved = 0.0;
  while (inflated_->occupiedAt(g.goal) && moved < g.back_len) {
    moved += step;
    g.goal = aim + g.back.normalized() * std::min(moved, g.back_len);
  }
  if (inflated_->occupiedAt(g.goal) && field_->distance(g.goal) < options_.radius_m) {
    return std::nullopt;
  }
  return g;
}

Planner::FrontEnd Planner::runFrontEnd(const PlanRequest& req, const LocalGoal& goal) const {
  FrontEnd front;
  front.local_goal = goal.goal;
  // A start just outside the map (tracking error at a bound) is searched from the nearest point
  // half a voxel inside; every path still begins at the real start (pathToBspline).
  const auto& b = inflated_->bounds();
  const double h = 0.5 * inflated_->resolution();
  const Vec3 start = b.outside(req.start.pos_m) > 0.0
                         ? Vec3(req.start.pos_m.cwiseMax(b.min + Vec3::Constant(h))
                                    .cwiseMin(b.max - Vec3::Constant(h)))
                         : req.start.pos_m;
  if ((goal.goal - start).norm() < 2.0 * inflated_->resolution()) {
    front.paths.push_back({start, goal.goal});
    return front;
  }
  frontend::TopoResult topo;
  if (options_.pipeline.has(CandidateSource::kTopo)) {
    topo = topo_.search(start, goal.goal, *inflated_, *field_, req.seed);
  } else {  // the ablation without topology: A* alone
    topo.status = inflated_->occupiedAt(start) ? frontend::TopoStatus::kStartInCollision
                                               : frontend::TopoStatus::kNoPath;
    topo.reason = "topo is not in planner.candidates";
  }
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

void Planner::addCommittedWay(const PlanRequest& req, FrontEnd* front) const {
  if (!options_.pipeline.has(CandidateSource::kCommittedWay)) return;
  std::optional<Path> way = committedWay(context(), req, front->local_goal);
  if (!way) return;
  const double length = pathLength(*way);
  const auto at = std::find_if(front->paths.begin(), front->paths.end(),
                               [&](const Path& p) { return pathLength(p) > length; });
  front->paths.insert(at, std::move(*way));
}

Vec3 Planner::aimAt(const PlanRequest& req) {
  const Vec3 aim = aimPoint(req);
  if (!options_.pipeline.has(AimRule::kYieldRestPoints)) return aim;
  return yieldRestPoints(context(), req, aim);
}

std::vector<bool> Planner::meetPeers(const std::vector<Path>& paths, const PlanRequest& req) const {
  std::vector<bool> meets(paths.size(), false);
  for (std::size_t i = 0; i < paths.size(); ++i) meets[i] = meetsPeer(paths[i], req);
  return meets;
}

bool Planner::meetsPeer(const Path& path, const PlanRequest& req) const {
  return !req.peers.empty() && collidesWithPeers(path, req);
}

bool Planner::collidesWithPeers(const Path& path, const PlanRequest& req) const {
  const double length = pathLength(path);
  const double v = options_.nominalSpeedMps();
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

}  // namespace swarmplan::planner
