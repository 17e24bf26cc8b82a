#include "swarmplan/swarm/agent.h"

#include <algorithm>
#include <cmath>

#include "swarmplan/common/check.h"
#include "swarmplan/traj/trajectory_distance.h"

namespace swarmplan::swarm {
namespace {

/// A trajectory that stays within reach_m of its start (all control points: convex hull) cannot
/// meet the far peers; one that leaves it is checked against them.
/// Under the range rule (left_out: peers out of range may be unknown), leaving the reach fails:
/// the rule assumes every new trajectory stays within it (peer_store.h).
bool conflictsBeyondReach(const traj::UniformBspline& own, const Vec3& start, double reach_m,
                          const std::vector<traj::PeerTrajectory>& far, double separation_m,
                          bool left_out) {
  if (far.empty() && !left_out) return false;
  double max_r = 0.0;
  for (int i = 0; i < own.numControlPoints(); ++i) {
    max_r = std::max(max_r, (own.controlPoint(i) - start).norm());
  }
  if (max_r <= reach_m) return false;
  if (left_out) return true;
  for (const auto& p : far) {
    if (traj::conflicts(own, p.traj, own.startTime(), separation_m)) return true;
  }
  return false;
}

}  // namespace

using traj::TrajectoryMsg;
using traj::UniformBspline;

Agent::Agent(AgentOptions options, const Vec3& start, TimeS t0, planner::TrajectoryPlanner* planner,
             ComputeTimeModel compute_time)
    : options_(std::move(options)),
      delay_check_(options_.delay_check, options_.v_max_mps, options_.separation_m),
      planner_(planner),
      compute_time_(std::move(compute_time)),
      peers_(options_.id, peerStoreOptions(options_)),
      audit_(options_.id, options_.audit, missionGoals(options_), options_.separation_m),
      outbox_(outboxOptions(options_), t0),
      brake_(swarm::brakeOptions(options_)),
      backoff_(options_.seed),
      latency_(options_.adaptive, options_.delay_check.window_s),
      clock_(options_.id, options_.clock, options_.peers.check) {
  SP_CHECK(planner_ != nullptr, "agent {} has no planner", options_.id);
  SP_CHECK(options_.knot_span_s > 0.0, "knot span {} must be > 0", options_.knot_span_s);
  // Hover at the start: four equal control points are a spline at rest.
  committed_ = UniformBspline(std::vector<Vec3>(4, start), t0, options_.knot_span_s);
  next_replan_s_ = t0 + options_.start_delay_s;
  stats_.delta_dc_configured_ms = delay_check_.windowS() * 1e3;
  stats_.delta_dc_final_ms = stats_.delta_dc_max_ms = stats_.delta_dc_configured_ms;
}

bool Agent::committedToGoal() const {
  return (committedRest() - options_.goal).norm() <= 0.5 * options_.goal_tolerance_m;
}

std::vector<TrajectoryMsg> Agent::announce(TimeS now) {
  std::vector<TrajectoryMsg> out;
  outbox_.publishOpening(committed_, now, &out);
  stats_.published = outbox_.published();
  return out;
}

std::vector<TrajectoryMsg> Agent::step(TimeS now, std::span<const TrajectoryMsg> inbox) {
  StepStart s = beginStep(now, inbox);
  if (s.plan) finishPlan(runPlan(*s.plan));
  return std::move(s.publish);
}

bool Agent::mayPlanAt(TimeS now) const {
  // step() plans only from kIdle at next_replan_s_; it brings next_replan_s_ forward to now
  // without a message only when a delay check fails or a parked drone wakes to give way.
  return now >= next_replan_s_ || (phase_ == AgentPhase::kDelayCheck && now >= dc_end_s_) ||
         (phase_ == AgentPhase::kDone && now >= next_parked_check_s_);
}

void Agent::checkNoPlanInFlight(const char* what) const {
  SP_CHECK(!plan_in_flight_, "agent {}: {} while the plan started at t = {} s is not finished",
           options_.id, what, plan_in_flight_ ? plan_in_flight_->now : 0.0);
}

Agent::StepStart Agent::beginStep(TimeS now, std::span<const TrajectoryMsg> inbox) {
  checkNoPlanInFlight("beginStep()");
  StepStart start;
  std::vector<TrajectoryMsg>& out = start.publish;
  peers_.expire(now);
  peers_.observeOwn(committed_, now);  // peers in range: this drone's reach now
  for (const auto& msg : inbox) onMessage(msg, now);
  auditPeers(now);
  if (watch_peers_ && options_.peer_brake && delay_check_.active() && now >= next_peer_watch_s_) {
    watchPeers(now);
  }
  // A brake committed since the last step, or at the first step the hover at the start: a drone
  // whose first replans fail is still known to its peers (else they would plan through it).
  outbox_.publishOpening(committed_, now, &out);

  if (phase_ == AgentPhase::kComputing && now >= ready_s_) {
    if (now + delay_check_.windowS() > point_a_s_ + 1e-9) {
      // Planning overran its budget: the new trajectory would start in the past.
      ++stats_.late_plans;
      phase_ = AgentPhase::kIdle;
    } else if (!delay_check_.active()) {  // one-step publication (EGO-Swarm-like)
      commit(now);
      outbox_.publishCommitted(committed_, now, &out);
      phase_ = AgentPhase::kIdle;
    } else {
      outbox_.publishNew(pending_, now, &out);
      dc_end_s_ = now + delay_check_.windowS();
      phase_ = AgentPhase::kDelayCheck;
    }
  }
  if (phase_ == AgentPhase::kDelayCheck && now >= dc_end_s_) {
    if (dc_conflict_) {
      recordEvent(&stats_, now, AgentEventKind::kDelayCheckFailure);
      // At once, or after a wait that moves two drones failing each other's checks apart.
      next_replan_s_ = now + backoff_.afterFailure(dc_conflict_new_, delay_check_.windowS());
    } else {
      backoff_.onPass();
      commit(now);
    }
    // Alg. 3 line 11: publish the trajectory now executed, committed either way.
    outbox_.publishCommitted(committed_, now, &out);
    phase_ = AgentPhase::kIdle;
  }
  if (phase_ == AgentPhase::kIdle && committedToGoal() && !replan_requested_) {
    phase_ = AgentPhase::kDone;
  }
  if (phase_ == AgentPhase::kDone && now >= next_parked_check_s_) {
    // Parked at the goal: wake up to give way to a waiting peer this drone blocks.
    next_parked_check_s_ = now + options_.replan_period_s;
    if (askGiveWay(committed_.position(now), now)) {
      phase_ = AgentPhase::kIdle;
      replan_requested_ = true;
      next_replan_s_ = now;
    }
  }
  // Loss recovery: the committed trajectory again, never while a `new` one is under check.
  outbox_.republishIfDue(committed_, now, phase_ == AgentPhase::kDelayCheck, &out);
  stats_.published = outbox_.published();
  stats_.republished = outbox_.republished();
  adaptWindow();
  if (phase_ == AgentPhase::kIdle && now >= next_replan_s_) start.plan = startPlan(now);
  return start;
}

void Agent::adaptWindow() {
  if (phase_ != AgentPhase::kIdle && phase_ != AgentPhase::kDone) return;  // a plan keeps its own
  if (!delay_check_.active()) return;
  // The window covers the delay and the residual clock disagreement: a receiver reads point A of
  // a new trajectory up to ε early (docs/design.md section 5, S1 (c)).
  const double base = options_.adaptive.enabled ? latency_.windowS() : options_.delay_check.window_s;
  const double window = base + clockResidualS();
  if (window == delay_check_.windowS()) return;
  delay_check_.setWindowS(window);
  recordWindow(&stats_, delay_check_.windowS());
}

double Agent::clockResidualS() const {
  double residual = clock_.maxResidualS();
  for (const int id : peers_.peerIds()) residual = std::max(residual, clock_.residualS(id));
  return residual;
}

void Agent::measureLatency(const TrajectoryMsg& msg, TimeS now) {
  const double latency_s = now - msg.stamp_s;
  latency_.add(latency_s);  // a negative latency (clock offset) is counted and taken as 0
  recordLatency(&stats_, latency_s, latency_.negative(),
                delay_check_.active() && latency_s > delay_check_.windowS());
}

void Agent::requestReplan(TimeS now) {
  checkNoPlanInFlight("requestReplan()");
  ++stats_.replan_requests;
  replan_requested_ = true;
  next_replan_s_ = std::min(next_replan_s_, now);
  if (phase_ == AgentPhase::kDone) phase_ = AgentPhase::kIdle;
}

void Agent::commitBrake(const BrakeChoice& brake, TimeS now) {
  committed_ = brake.trajectory;
  trimHistory(&committed_, now, options_.history_s);
  phase_ = AgentPhase::kIdle;  // a pending plan started from the old trajectory: drop it
  next_replan_s_ = std::min(next_replan_s_, now);
  outbox_.queueBrake();
  if (brake.clearance_m < options_.separation_m) ++stats_.brakes_near_peer;
  recordEvent(&stats_, now, AgentEventKind::kEmergencyStop);
}

bool Agent::onTrajectoryUnsafe(TimeS now, TimeS t_unsafe) {
  checkNoPlanInFlight("onTrajectoryUnsafe()");
  requestReplan(now);
  const auto brake = brakeForUnsafe(committed_, peers_, now, t_unsafe, brake_, clockWidening());
  if (!brake) return false;  // a replan has time, or the drone already stops as fast
  commitBrake(*brake, now);
  return true;
}

void Agent::watchPeers(TimeS now) {
  next_peer_watch_s_ = now + kPeerWatchPeriodS;
  // Each peer's collide distance and clearance widened by its clock disagreement, like every
  // other conflict test against it.
  const PeerWidening widen = clockWidening();
  const std::optional<TimeS> t_hit = firstPeerCollision(committed_, peers_, now, brake_, widen);
  if (!t_hit) {
    watch_peers_ = false;
    return;
  }
  const auto brake = brakeForPeer(committed_, peers_, now, *t_hit, pointA(now), brake_, widen);
  if (!brake) return;  // not yet, already stopping as fast, or no clearer than flying on
  commitBrake(*brake, now);
  ++stats_.peer_brakes;
}

void Agent::delayCheck(TrajectoryMsg::Kind kind, const UniformBspline& peer, double widen_m,
                       TimeS now) {
  const double t0 = options_.cpu_clock ? options_.cpu_clock() : 0.0;
  const bool clear_of_pending = delay_check_.options().rule == DelayCheckRule::kConflict &&
                                boxesApart(pending_, peer, now, delay_check_.sweptDistanceM(widen_m));
  const auto failsCheck = [&] {
    switch (kind) {
      case TrajectoryMsg::Kind::kBrake:
        return delay_check_.brakeFails(pending_, peer, now, widen_m);
      case TrajectoryMsg::Kind::kCommitted:
        return delay_check_.committedFails(pending_, peer, now, widen_m);
      case TrajectoryMsg::Kind::kNew:
        break;
    }
    return delay_check_.fails(pending_, peer, now, widen_m);
  };
  if (!clear_of_pending && failsCheck()) {
    dc_conflict_ = true;
    if (kind == TrajectoryMsg::Kind::kNew) dc_conflict_new_ = true;
  }
  ++stats_.delay_check_tests;
  if (options_.cpu_clock) stats_.delay_check_cpu_ms += (options_.cpu_clock() - t0) * 1e3;
}

void Agent::onMessage(const TrajectoryMsg& received, TimeS now) {
  // The peer's trajectory on this drone's clock (clock_sync.h): its stamps less its estimated
  // offset; the order of its messages stays the sender's.
  const double offset_s = clock_.offsetS(received.agent_id);
  TrajectoryMsg shifted;
  if (offset_s != 0.0) {
    shifted = received;
    shifted.stamp_s -= offset_s;
    shifted.start_time_s -= offset_s;
  }
  const TrajectoryMsg& msg = offset_s != 0.0 ? shifted : received;
  const InsertResult inserted = peers_.accept(msg, now, received.stamp_s);
  if (inserted.plausible) measureLatency(msg, now);
  if (!inserted.accepted()) return;  // rejected and counted
  // Out of range (peer_store.h): it cannot come near what this drone flies before it hears from
  // the peer again, so it fails no check, calls for no replan and gives the watch nothing to see.
  if (inserted.out_of_range) return;
  // A re-publication of the committed trajectory already stored carries nothing new: it was in
  // the store when the pending plan started (then the CHECK saw it) or arrived during the watch
  // (then it was checked on arrival); and it already called for any replan it warrants.
  if (inserted.unchanged) {
    ++stats_.unchanged_received;
    return;
  }
  const UniformBspline peer = msg.toBspline();
  const double widen_m = clockWidenM(msg.agent_id);
  const bool watching = phase_ == AgentPhase::kComputing || phase_ == AgentPhase::kDelayCheck;
  if (watching) delayCheck(msg.kind, peer, widen_m, now);
  if (msg.isCommitted()) watch_peers_ = true;  // watchPeers() looks at it this step
  // A peer trajectory that conflicts with what this drone executes calls for a replan now.
  const double sep = options_.separation_m + widen_m;
  const bool may_conflict =
      !boxesApart(committed_, peer, now, sep) && traj::conflicts(committed_, peer, now, sep);
  if (phase_ != AgentPhase::kDone && may_conflict) {
    next_replan_s_ = std::min(next_replan_s_, now);
  }
  if (phase_ == AgentPhase::kDone && may_conflict) {
    phase_ = AgentPhase::kIdle;
    replan_requested_ = true;  // else step() would return to kDone before the replan starts
    next_replan_s_ = now;
  }
}

void Agent::extendCommittedTo(TimeS t) {
  if (committed_.endTime() >= t) return;
  const int extra = static_cast<int>(std::ceil((t - committed_.endTime()) / committed_.knotSpan()));
  Eigen::Matrix3Xd q(3, committed_.numControlPoints() + extra);
  q.leftCols(committed_.numControlPoints()) = committed_.controlPoints();
  const Vec3 last = committed_.controlPoint(committed_.numControlPoints() - 1);
  for (int i = 0; i < extra; ++i) q.col(committed_.numControlPoints() + i) = last;
  committed_.setControlPoints(q);
}

Path Agent::committedWay(TimeS from) const {
  Path way;
  const double rest = std::max(from, committed_.restTime());
  const double dt = committed_.knotSpan();
  for (double t = from; t < rest; t += dt) way.push_back(committed_.position(t));
  way.push_back(committed_.position(rest));
  return way;
}

TimeS Agent::pointA(TimeS now) const {
  // The first knot of the committed trajectory after planning and the delay check end.
  const double dt = committed_.knotSpan();
  const double earliest = now + options_.plan_budget_s + delay_check_.windowS();
  return committed_.startTime() + std::ceil((earliest - committed_.startTime()) / dt - 1e-9) * dt;
}

planner::PlanRequest Agent::startPlan(TimeS now) {
  replan_requested_ = false;
  const double dt = committed_.knotSpan();
  point_a_s_ = pointA(now);
  extendCommittedTo(point_a_s_ + dt);

  planner::PlanRequest req;
  req.start_time_s = point_a_s_;
  req.start.pos_m = committed_.position(point_a_s_);
  req.start.vel_mps = committed_.velocity(point_a_s_);
  req.start.acc_mps2 = committed_.acceleration(point_a_s_);
  req.committed_rest = committedRest();
  req.committed_way = committedWay(point_a_s_);
  aim(&req, now);
  // Peers that cannot come near the new trajectory stay out of the plan: Alg. 1, J_w and the
  // CHECK cost grows with every peer, and with many drones most are far away. The new
  // trajectory is expected within reach of A (checked below).
  const double reach_m = 2.0 * options_.horizon_m;
  std::vector<traj::PeerTrajectory> far;
  for (auto& p : peers_.trajectories()) {
    // The planner's CHECK keeps the separation widened by the peer's clock disagreement.
    p.radius_m += clockWidenM(p.agent_id);
    if (comesWithin(p.traj, req.start.pos_m, point_a_s_, reach_m + options_.separation_m)) {
      req.peers.push_back(std::move(p));
    } else {
      far.push_back(std::move(p));
    }
  }
  stats_.planned_peer_trajectories += static_cast<std::int64_t>(req.peers.size());
  req.seed = options_.seed * 1000003ULL + static_cast<std::uint64_t>(stats_.replans);
  plan_in_flight_ = PlanInFlight{now, req.start.pos_m, reach_m, std::move(far)};
  return req;
}

planner::PlanResult Agent::runPlan(const planner::PlanRequest& request) {
  if (!options_.cpu_clock) return planner_->plan(request);
  const double t0 = options_.cpu_clock();
  planner::PlanResult result = planner_->plan(request);
  result.timing.cpu_ms = (options_.cpu_clock() - t0) * 1e3;
  return result;
}

void Agent::finishPlan(planner::PlanResult result) {
  SP_CHECK(plan_in_flight_, "agent {}: finishPlan() without a started plan", options_.id);
  const PlanInFlight started = std::move(*plan_in_flight_);
  plan_in_flight_.reset();
  const TimeS now = started.now;
  const double dt = committed_.knotSpan();
  const double compute_s = std::max(0.0, compute_time_(result));
  recordPlanCall(&stats_, compute_s, result);
  next_replan_s_ = now + std::max(compute_s, options_.replan_period_s);
  if (!result.ok()) {
    recordPlanFailure(&stats_, planner::toString(result.status),
                      std::string(planner::toString(result.status)) + ": " + result.reason);
    // Retry as soon as this computation would have ended.
    next_replan_s_ = now + std::max(compute_s, 0.5 * options_.replan_period_s);
  } else if (std::abs(result.trajectory.knotSpan() - dt) > 1e-9 ||
             std::abs(result.trajectory.startTime() - point_a_s_) > 1e-9) {
    recordPlanFailure(&stats_, "off knot grid",
                      "planner returned a trajectory off the agent's knot grid");
  } else if (conflictsBeyondReach(result.trajectory, started.start, started.reach_m, started.far,
                                  options_.separation_m, peers_.rangeRule())) {
    recordPlanFailure(&stats_, "leaves reach into a far peer",
                      "the trajectory left the planning neighbourhood into a far peer's path");
  } else {
    if (result.waiting) ++stats_.waiting_plans;
    pending_ = result.trajectory;
    ready_s_ = now + compute_s;
    dc_conflict_ = dc_conflict_new_ = false;
    phase_ = AgentPhase::kComputing;
  }
  last_plan_ = std::move(result);
}

std::optional<GiveWay> Agent::askGiveWay(const Vec3& from, TimeS now) const {
  const GiveWayQuery me{options_.id, from, options_.goal, options_.goal_tolerance_m,
                        committedRest()};
  std::vector<PeerIntent> peers = peerIntents(peers_, options_.peer_goals, now);
  std::erase_if(peers, [&](const PeerIntent& p) { return audit_.flagged(p.id); });
  return giveWay(me, peers, options_.give_way);
}

void Agent::aim(planner::PlanRequest* req, TimeS now) {
  if (now >= aside_until_s_) {
    if (const auto gw = askGiveWay(committed_.position(now), now)) {
      aside_ = gw->aim;
      aside_until_s_ = now + options_.give_way.hold_s;
      recordEvent(&stats_, now, AgentEventKind::kGiveWay);
    }
  }
  if (now < aside_until_s_) {
    req->local_goal = aside_;
    return;
  }
  const Vec3 to_goal = options_.goal - req->start.pos_m;
  const double d = to_goal.norm();
  req->local_goal = d <= options_.horizon_m
                        ? options_.goal
                        : Vec3(req->start.pos_m + to_goal / d * options_.horizon_m);
  req->goal = options_.goal;
  req->horizon_m = options_.horizon_m;
}

void Agent::commit(TimeS now) {
  // Splice: committed control points before A, then the new ones (which start with the
  // committed control points at A, so the result is the same spline up to A).
  const double dt = committed_.knotSpan();
  const int j = static_cast<int>(std::lround((point_a_s_ - committed_.startTime()) / dt));
  SP_CHECK(j >= 0 && j + 3 <= committed_.numControlPoints(),
           "point A outside the committed spline");
  Eigen::Matrix3Xd q(3, j + pending_.numControlPoints());
  q.leftCols(j) = committed_.controlPoints().leftCols(j);
  q.rightCols(pending_.numControlPoints()) = pending_.controlPoints();
  committed_ = UniformBspline(q, committed_.startTime(), dt, committed_.degree());
  trimHistory(&committed_, now, options_.history_s);
  ++stats_.commits;
  watch_peers_ = true;  // the new trajectory against the executed peer ones held
}

}  // namespace swarmplan::swarm
