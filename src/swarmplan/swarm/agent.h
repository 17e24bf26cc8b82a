// One drone's decentralized planning loop as a clock-free, transport-free state machine
// (docs/design.md, "The Agent"): it is fed (time, received messages) and answers with the messages
// to publish; the trajectory to track is committed(). The simulator drives it in simulated time,
// the DDS runtime with the wall clock.
//
// Replanning (Algorithm 3): the new trajectory starts at a point A ahead on the committed one, on
// one of its knots, far enough ahead that planning (plan_budget_s) and the delay check (δ_DC) end
// before A is reached. Every trajectory of one agent shares the same knot span, so committing
// splices the new control points onto the committed spline at A exactly (the first three control
// points of the new spline are those of the committed one at A). Committed trajectories end at
// rest: a drone whose replans keep failing comes to a safe stop.
//
// Emergency brake (docs/design.md, "The emergency brake"): when the drone's own sensing finds the
// committed trajectory unsafe so soon that no replan could take over in time
// (onTrajectoryUnsafe), or a peer's executed trajectory is found to collide with it that soon
// (peer_brake, with a delay check only), the agent drops any pending plan and commits a stop
// along its path at once, without a delay check, published as a `brake`. The stop is chosen
// (brake.h) among candidates (later starts, gentler decelerations) that still come to rest where
// the committed trajectory is known safe, for the largest clearance from every peer trajectory it
// holds. Receivers give a brake priority: it fails a pending trajectory it conflicts with
// whatever the danger set, and a receiver that would collide with it too soon for a replan brakes
// in turn.
//
// Liveness (docs/design.md, "Liveness"): every plan aims along the planner's route to the goal
// (PlanRequest::goal), except while the drone gives way (give_way.h) to a waiting peer it
// blocks: then it aims aside for give_way.hold_s. A drone parked at its goal wakes up to give
// way, and returns when nobody needs the space.
//
// step() in halves (for a simulator that plans many agents at once, sim/swarm_world.h):
// beginStep() does all of step() up to the plan call and returns the messages to publish now and,
// when a replan is due, its request; runPlan() calls the planner (touching nothing of the agent
// but its planner, so agents may run it on different threads); finishPlan() takes the result.
// What a step publishes never depends on the plan started in it (a plan's trajectory goes out at
// a later step, when its computation time has elapsed), so step() == beginStep + runPlan +
// finishPlan exactly.
//
// States and transitions (AgentPhase; docs/design.md, "The Agent", draws the same), with the
// file that owns each:
//
//   idle --now >= next replan: point A, aim, plan call--> computing            (agent.cc)
//        \--the plan fails (status, off the knot grid, leaves its reach into a far peer)-->
//            idle, retried after max(compute, period / 2) or the period       (agent.cc)
//   computing --ready, too late to start at A--> idle (late plan)              (agent.cc)
//   computing --ready, no delay check--> splice at A, publish `committed` --> idle
//   computing --ready--> publish `new` --> delay check, for δ_DC               (outbox.cc)
//   computing, delay check --a received trajectory fails the check--> conflict (delay_check.cc)
//   delay check --δ_DC elapsed, no conflict--> splice at A, publish `committed` --> idle
//   delay check --δ_DC elapsed, conflict--> keep the committed trajectory, publish it again,
//        replan now --> idle
//   idle --the committed trajectory rests at the goal, no replan asked--> done
//   done --parked wake-up, every replan_period_s: the give-way rule finds a waiting peer this
//        drone blocks--> idle, replan now                                      (give_way.cc)
//   done --a received peer trajectory conflicts with the committed one, or requestReplan()-->
//        idle, replan now
//   any --brake: the drone's sensing (onTrajectoryUnsafe) or the peer watch (peer_brake) finds
//        that the stop cannot wait--> commit the chosen stop, drop the pending plan, replan
//        now, publish `brake` at the next step --> idle                        (brake.cc)
//
// Not phases: giving way is an aim (aim(): aside for give_way.hold_s from the plan that found
// the waiting peer, then the rule is asked again; give_way.cc); the peer watch runs after each
// received executed trajectory and each commit, then every 20 ms while a collision is possible;
// the committed trajectory is republished when nothing went out as committed for
// republish_period_s
// (outbox.cc); counters and the event timeline are agent_stats.h. Options: agent_options.h.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "swarmplan/planner/plan_types.h"
#include "swarmplan/swarm/agent_options.h"
#include "swarmplan/swarm/agent_stats.h"
#include "swarmplan/swarm/brake.h"
#include "swarmplan/swarm/check_backoff.h"
#include "swarmplan/swarm/clock_sync.h"
#include "swarmplan/swarm/delay_check.h"
#include "swarmplan/swarm/give_way.h"
#include "swarmplan/swarm/latency_monitor.h"
#include "swarmplan/swarm/outbox.h"
#include "swarmplan/swarm/peer_audit.h"
#include "swarmplan/swarm/peer_store.h"
#include "swarmplan/traj/trajectory_msg.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::swarm {

enum class AgentPhase { kIdle, kComputing, kDelayCheck, kDone };

/// Charged planning time (seconds) for one plan call: fixed, or measured from PlanResult timing.
using ComputeTimeModel = std::function<double(const planner::PlanResult&)>;

class Agent {
 public:
  Agent(AgentOptions options, const Vec3& start, TimeS t0, planner::TrajectoryPlanner* planner,
        ComputeTimeModel compute_time);

  /// Before the first step (a drone held at its start, e.g. until its peers' clocks are
  /// measured): the committed trajectory, the hover at the start, to publish now so that every
  /// peer already plans around this drone; the first step then does not publish it again. Empty
  /// once anything was published.
  std::vector<traj::TrajectoryMsg> announce(TimeS now);
  /// Advances the state machine to `now` with the messages received since the last step.
  /// Returns the messages to publish now. Plans (synchronously) when a replan is due.
  std::vector<traj::TrajectoryMsg> step(TimeS now, std::span<const traj::TrajectoryMsg> inbox);

  /// What beginStep() leaves to do: the messages to publish now and, if a replan is due, the
  /// request to hand to runPlan() and then finishPlan().
  struct StepStart {
    std::vector<traj::TrajectoryMsg> publish;
    std::optional<planner::PlanRequest> plan;
  };
  /// step() up to the plan call. A started plan must be finished (finishPlan) before the next
  /// beginStep(), onTrajectoryUnsafe() or requestReplan(); throws UsageError otherwise.
  StepStart beginStep(TimeS now, std::span<const traj::TrajectoryMsg> inbox);
  /// The plan call of the step: the agent's planner on `request` (nothing else of the agent is
  /// read or written).
  planner::PlanResult runPlan(const planner::PlanRequest& request);
  /// Takes the result of the plan beginStep() started (counted, checked, pending or failed).
  void finishPlan(planner::PlanResult result);
  /// A scheduling hint: false when a step at `now` with an empty inbox cannot plan (true may
  /// still not plan). The simulator keeps such steps off its thread pool.
  [[nodiscard]] bool mayPlanAt(TimeS now) const;

  /// The trajectory to track (valid at every time; at rest after its end).
  [[nodiscard]] const traj::UniformBspline& committed() const { return committed_; }
  [[nodiscard]] AgentPhase phase() const { return phase_; }
  [[nodiscard]] const AgentStats& stats() const { return stats_; }
  [[nodiscard]] const PeerStore& peers() const { return peers_; }
  [[nodiscard]] const AgentOptions& options() const { return options_; }
  /// The last plan result (for pictures and logs); empty before the first plan.
  [[nodiscard]] const std::optional<planner::PlanResult>& lastPlan() const { return last_plan_; }
  /// True once the committed trajectory ends at the goal.
  [[nodiscard]] bool committedToGoal() const;
  /// Where the committed trajectory comes to rest (its end).
  [[nodiscard]] Vec3 committedRest() const { return committed_.position(committed_.endTime()); }
  /// The committed trajectory from `from` to where it comes to rest, one point per knot span
  /// (PlanRequest::committed_way).
  [[nodiscard]] Path committedWay(TimeS from) const;

  /// Asks for a replan at the next step at or after `now`, also when the committed trajectory
  /// already ends at the goal (e.g. the drone's own map changed under it). While a plan is being
  /// computed or delay-checked, the replan follows it.
  void requestReplan(TimeS now);

  /// The drone's sensing says the committed trajectory is unsafe from t_unsafe on. Asks for a
  /// replan and, if the plain stop would not come to rest before t_unsafe - brake_reaction_s
  /// (brakeForUnsafe, brake.h), brakes: the chosen stop becomes the committed trajectory, any
  /// pending plan is dropped and the next step() publishes it. Returns true when it braked.
  bool onTrajectoryUnsafe(TimeS now, TimeS t_unsafe);

  /// A state peer `id` published, stamped `stamp_s` (the DDS runtime's state stream): checked
  /// against the peer's committed trajectory held (peer_audit.h).
  void onPeerState(int id, TimeS stamp_s, const Vec3& position, TimeS now);
  /// The transport saw two writers claim peer `id`'s identity (peer_audit.h).
  void onTwoWriters(int id, TimeS now);
  /// What this drone holds against its peers, and whether one keeps it from its goal.
  [[nodiscard]] const PeerAudit& audit() const { return audit_; }

  /// The brake parameters of this agent (from its options).
  [[nodiscard]] const BrakeOptions& brakeOptions() const { return brake_; }

  /// The delay check this agent runs on its new trajectories (mode, window, danger set, rule).
  [[nodiscard]] const DelayCheck& delayCheck() const { return delay_check_; }

  /// Clock sync (clock_sync.h; docs/design.md, "Clocks that disagree"): the clock messages
  /// received since the last call, at `now`; returns those to send now. Call before step().
  /// Every peer trajectory is then read on this drone's clock (its stamps less the peer's
  /// estimated offset), and every conflict test against it widened by v_max times the residual
  /// disagreement (the estimate's bound; agent.clock_offset_limit_ms before the first one).
  std::vector<ClockMsg> clockStep(TimeS now, std::span<const ClockMsg> inbox) {
    return clock_.step(now, inbox);
  }
  [[nodiscard]] const ClockSync& clockSync() const { return clock_; }
  /// v_max times peer `id`'s residual clock disagreement: the separation to it is widened by
  /// this in every conflict test.
  [[nodiscard]] double clockWidenM(int id) const {
    return options_.v_max_mps * clock_.residualS(id);
  }
  /// The largest residual clock disagreement of a peer measured or held (a peer held but not
  /// measured yet: agent.clock_offset_limit_ms): the delay check's window grows by it.
  [[nodiscard]] double clockResidualS() const;
  /// clockWidenM as the brake's per-peer widening (brake.h), valid while this agent lives.
  [[nodiscard]] PeerWidening clockWidening() const {
    return [this](int id) { return clockWidenM(id); };
  }

 private:
  void onMessage(const traj::TrajectoryMsg& msg, TimeS now);
  /// Alg. 3: a watched peer's `new` trajectory received during the window fails the check of the
  /// pending one (sets dc_conflict_; DelayCheck::fails), a changed committed one when it
  /// conflicts (DelayCheck::committedFails), a brake that conflicts whatever the danger set (the
  /// brake was not delay-checked). Under the conflict rule a peer whose control-point box stays
  /// clear of the pending one's by the swept distance can fail neither (boxesApart: the same
  /// verdict, without sampling). Counted and timed in stats_.
  void delayCheck(traj::TrajectoryMsg::Kind kind, const traj::UniformBspline& peer, double widen_m,
                  TimeS now);
  /// Commits `brake` as an emergency stop at `now` (published as a `brake` by the next step).
  void commitBrake(const BrakeChoice& brake, TimeS now);
  /// peer_brake: while the committed trajectory may collide with an executed peer trajectory
  /// held (checked after each such message and each commit, then every kPeerWatchPeriodS until
  /// it does not), brake when brakeForPeer (brake.h) says so.
  void watchPeers(TimeS now);
  static constexpr double kPeerWatchPeriodS = 0.02;
  /// Latency of a plausible message: counted, fed to the latency monitor.
  void measureLatency(const traj::TrajectoryMsg& msg, TimeS now);
  /// Between plans (idle or done): the delay check takes the latency monitor's window.
  void adaptWindow();
  /// The first half of a replan: point A, the aim, the peers in reach; keeps what finishPlan
  /// needs in plan_in_flight_.
  planner::PlanRequest startPlan(TimeS now);
  /// Point A of a replan started at `now`: the first knot of the committed trajectory at or after
  /// now + plan_budget_s + δ_DC (where a replan started now could take over at the earliest).
  [[nodiscard]] TimeS pointA(TimeS now) const;
  void checkNoPlanInFlight(const char* what) const;
  /// Splices the pending trajectory onto the committed one at A.
  void commit(TimeS now);
  /// Appends rest control points so the committed spline covers t (knot-aligned).
  void extendCommittedTo(TimeS t);
  /// The goal watch of the audit at `now`; a new flag goes on the timeline (agent_audit.cc).
  void auditPeers(TimeS now);
  /// Puts the audit's flags raised after the first `before` on the timeline.
  void recordFlagsSince(std::size_t before, TimeS now);
  /// The give-way rule at `now` from `from` (aim() starts and counts the step aside); flagged
  /// peers are not given way to.
  [[nodiscard]] std::optional<GiveWay> askGiveWay(const Vec3& from, TimeS now) const;
  /// Sets the aim of a plan from `from` at `now`: aside while giving way, else the route to the
  /// goal (req->goal) with the straight-line point horizon_m ahead as fallback.
  void aim(planner::PlanRequest* req, TimeS now);

  AgentOptions options_;
  DelayCheck delay_check_;
  planner::TrajectoryPlanner* planner_;
  ComputeTimeModel compute_time_;
  PeerStore peers_;
  PeerAudit audit_;
  Outbox outbox_;
  BrakeOptions brake_;
  traj::UniformBspline committed_;
  AgentPhase phase_ = AgentPhase::kIdle;
  TimeS next_replan_s_ = 0.0;
  TimeS ready_s_ = 0.0;    // computing ends
  TimeS dc_end_s_ = 0.0;   // delay check ends
  TimeS point_a_s_ = 0.0;  // start time of the pending trajectory
  traj::UniformBspline pending_;
  bool dc_conflict_ = false;
  bool dc_conflict_new_ = false;  // ... with a peer's new trajectory (check_backoff.h)
  CheckBackoff backoff_;
  bool replan_requested_ = false;
  bool watch_peers_ = false;  // watchPeers() is due (a possible collision with a peer)
  TimeS next_peer_watch_s_ = 0.0;
  Vec3 aside_ = Vec3::Zero();        // aim while giving way
  TimeS aside_until_s_ = -1.0;       // giving way until then
  TimeS next_parked_check_s_ = 0.0;  // a parked drone asks the give-way rule then
  LatencyMonitor latency_;
  ClockSync clock_;
  AgentStats stats_;
  std::optional<planner::PlanResult> last_plan_;
  /// A plan started by beginStep() and not finished yet.
  struct PlanInFlight {
    TimeS now = 0.0;
    Vec3 start = Vec3::Zero();  // the request's start position (at point A)
    double reach_m = 0.0;
    std::vector<traj::PeerTrajectory> far;  // peers left out of the request
  };
  std::optional<PlanInFlight> plan_in_flight_;
};

}  // namespace swarmplan::swarm
