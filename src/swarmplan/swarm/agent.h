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
// Emergency brake: when the drone's own sensing finds the committed trajectory unsafe so soon that
// no replan could take over in time (onTrajectoryUnsafe), the agent drops any pending plan and
// commits a stop along its path at brake_decel_mps2, at once and without a delay
// check: stopping short is always preferred to flying into a seen obstacle.
//
// Deadlock breaking: a drone that has not come stall.progress_m closer to its goal within
// stall.time_s (e.g. drones meeting head-on in a symmetric crowd, where each one's only path is
// blocked by the others) aims its local goal stall.detour_angle_deg to the right of the goal
// direction for stall.detour_time_s (k stalls in a row: k times the angle, at most 90 degrees).
// With every drone keeping right the crowd turns into a roundabout.
//
//   idle --plan ok--> computing --ready--> (none: commit) | publish `new` --> delay check
//   delay check --δ_DC elapsed, no conflict--> commit, publish `committed`
//   delay check --conflict--> keep the committed trajectory, publish it again
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "swarmplan/planner/plan_types.h"
#include "swarmplan/swarm/delay_check.h"
#include "swarmplan/swarm/latency_monitor.h"
#include "swarmplan/swarm/peer_store.h"
#include "swarmplan/traj/trajectory_msg.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::swarm {

/// Deadlock breaking (docs/design.md, "Liveness"): the stall watch and the right-hand detour.
struct StallOptions {
  double time_s = 2.0;             ///< no progress for this long is a stall (0: never detour)
  double progress_m = 0.3;         ///< progress: the distance to the goal shrank by this much
  double detour_angle_deg = 30.0;  ///< local goal direction turned right (about +z) by this
  double detour_time_s = 2.0;      ///< a detour lasts this long
};

struct AgentOptions {
  int id = 0;
  Vec3 goal = Vec3::Zero();
  double radius_m = 0.2;
  double v_max_mps = 2.0;
  DelayCheckOptions delay_check;  ///< mode, failure rule, δ_DC and t_max (Alg. 2-3)
  double replan_period_s = 0.25;  ///< time between the starts of two replans
  double horizon_m = 7.0;         ///< local goal distance along the straight line to the goal
  double knot_span_s = 0.15;      ///< dt of every trajectory this agent makes (planner must match)
  double plan_budget_s = 0.05;    ///< planning time reserved when choosing point A
  double goal_tolerance_m = 0.3;
  double separation_m = 0.5;      ///< required centre distance in conflict checks
  double history_s = 1.0;         ///< committed trajectory kept behind the current time
  double brake_decel_mps2 = 4.0;  ///< deceleration of an emergency stop
  double brake_reaction_s = 0.1;  ///< brake when the unsafe time is within the stop time plus this
  StallOptions stall;             ///< deadlock breaking
  std::uint64_t seed = 1;
  PeerStoreOptions peers;         ///< what is accepted from the radio (message_check.h)
  AdaptiveDelayOptions adaptive;  ///< latency-aware δ_DC (latency_monitor.h)
  /// Re-publish the committed trajectory when nothing was published as committed for this long
  /// (not during a delay check), so a lost committed message is recovered; 0: never.
  double republish_period_s = 0.0;
};

/// When a counted event happened (the replay's timeline): kind is "delay_check_failure",
/// "emergency_stop" or "detour".
struct AgentEvent {
  double t_s = 0.0;
  const char* kind = "";
};

/// Counters for the run summary.
struct AgentStats {
  int replans = 0;               ///< plan calls
  int plan_failures = 0;         ///< plan calls without a trajectory (status != success)
  int late_plans = 0;            ///< plans that finished too late to reach A in time
  int delay_check_failures = 0;  ///< new trajectories dropped by the delay check
  int commits = 0;
  int published = 0;
  int replan_requests = 0;  ///< requestReplan() calls (e.g. the drone's map changed)
  int emergency_stops = 0;  ///< brakes committed by onTrajectoryUnsafe()
  int detours = 0;          ///< stalls answered by a right-hand detour
  /// Peer trajectories (committed and new ones) handed to the planner, summed over plan calls.
  std::int64_t planned_peer_trajectories = 0;
  std::vector<double> compute_ms;  ///< charged compute time of every plan call
  std::string last_failure;        ///< reason of the last failed plan
  /// Failed plan calls by class: a PlanStatus name, or the agent's own "off knot grid" and
  /// "leaves reach into a far peer". Sums to plan_failures.
  std::map<std::string, int> plan_failures_by_reason;
  /// Topological candidates of every plan call by verdict (index: planner::CandidateVerdict).
  std::array<int, planner::kVerdictCount> candidate_verdicts{};
  /// Delay check failures, emergency stops and detours, in time order.
  std::vector<AgentEvent> events;
  /// Latency (receive time - stamp, ms, negative ones clamped to 0) of every plausible message.
  std::vector<double> latency_ms;
  int late_beyond_dc = 0;      ///< messages whose latency exceeded the δ_DC in use
  int negative_latencies = 0;  ///< stamps ahead of the receive time (clock offset)
  int republished = 0;         ///< periodic re-publications of the committed trajectory
  int unchanged_received = 0;  ///< received re-publications of an unchanged committed trajectory
  double delta_dc_configured_ms = 0.0;  ///< δ_DC configured (the floor of the adaptive one)
  double delta_dc_final_ms = 0.0;       ///< δ_DC in use at the end
  double delta_dc_max_ms = 0.0;         ///< largest δ_DC used
};

enum class AgentPhase { kIdle, kComputing, kDelayCheck, kDone };

/// Charged planning time (seconds) for one plan call: fixed, or measured from PlanResult timing.
using ComputeTimeModel = std::function<double(const planner::PlanResult&)>;

class Agent {
 public:
  Agent(AgentOptions options, const Vec3& start, TimeS t0, planner::TrajectoryPlanner* planner,
        ComputeTimeModel compute_time);

  /// Advances the state machine to `now` with the messages received since the last step.
  /// Returns the messages to publish now. Plans (synchronously) when a replan is due.
  std::vector<traj::TrajectoryMsg> step(TimeS now, std::span<const traj::TrajectoryMsg> inbox);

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

  /// Asks for a replan at the next step at or after `now`, also when the committed trajectory
  /// already ends at the goal (e.g. the drone's own map changed under it). While a plan is being
  /// computed or delay-checked, the replan follows it.
  void requestReplan(TimeS now);

  /// The drone's sensing says the committed trajectory is unsafe from t_unsafe on. Asks for a
  /// replan and, if the brake (brakeTrajectory(now)) would not come to rest before t_unsafe -
  /// brake_reaction_s, brakes: the brake becomes the committed trajectory, any pending plan is
  /// dropped and the next step() publishes it. Returns true when it braked.
  bool onTrajectoryUnsafe(TimeS now, TimeS t_unsafe);

  /// The committed trajectory unchanged up to the first knot after `now`, then a stop along its
  /// control polygon, the control-point speed falling by brake_decel_mps2 · dt per knot span,
  /// ending at rest. On the agent's knot grid.
  [[nodiscard]] traj::UniformBspline brakeTrajectory(TimeS now) const;

  /// The delay check this agent runs on its new trajectories (mode, window, danger set, rule).
  [[nodiscard]] const DelayCheck& delayCheck() const { return delay_check_; }

 private:
  void onMessage(const traj::TrajectoryMsg& msg, TimeS now);
  /// Latency of a plausible message: counted, fed to the latency monitor.
  void measureLatency(const traj::TrajectoryMsg& msg, TimeS now);
  /// Between plans (idle or done): the delay check takes the latency monitor's window.
  void adaptWindow();
  void startPlan(TimeS now);
  void commit(TimeS now);
  traj::TrajectoryMsg makeMsg(const traj::UniformBspline& spline, traj::TrajectoryMsg::Kind kind,
                              TimeS now);
  /// Appends rest control points so the committed spline covers t (knot-aligned).
  void extendCommittedTo(TimeS t);
  void trimHistory(TimeS now);
  /// A plan call without a trajectory to watch: counted in total and by class, text kept.
  void countPlanFailure(const std::string& reason_class, std::string text);
  /// Stall watch at a plan start `d` from the goal: progress resets it; no progress for
  /// stall.time_s starts a detour.
  void watchProgress(double d, TimeS now);
  /// The local goal of a plan from `from` at `now`: along the goal direction, or turned right
  /// during a detour.
  [[nodiscard]] Vec3 localGoal(const Vec3& from, TimeS now) const;

  AgentOptions options_;
  DelayCheck delay_check_;
  planner::TrajectoryPlanner* planner_;
  ComputeTimeModel compute_time_;
  PeerStore peers_;
  traj::UniformBspline committed_;
  AgentPhase phase_ = AgentPhase::kIdle;
  TimeS next_replan_s_ = 0.0;
  TimeS ready_s_ = 0.0;    // computing ends
  TimeS dc_end_s_ = 0.0;   // delay check ends
  TimeS point_a_s_ = 0.0;  // start time of the pending trajectory
  traj::UniformBspline pending_;
  bool dc_conflict_ = false;
  bool replan_requested_ = false;
  bool publish_committed_ = false;     // an emergency stop waits to be published
  double best_goal_distance_m_ = 0.0;  // closest to the goal at a plan start so far
  TimeS last_progress_s_ = 0.0;        // when best_goal_distance_m_ last shrank by the progress
  TimeS detour_until_s_ = -1.0;
  int stalls_in_a_row_ = 0;  // detours since the last progress
  std::uint64_t seq_ = 0;
  LatencyMonitor latency_;
  TimeS last_committed_pub_s_ = 0.0;  // last publication of a `committed` message
  AgentStats stats_;
  std::optional<planner::PlanResult> last_plan_;
};

}  // namespace swarmplan::swarm
