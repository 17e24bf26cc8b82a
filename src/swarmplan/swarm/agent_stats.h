// An Agent's counters for the run summary (setup/agent_stats_json.h writes them) and the
// timeline of its events, with the few functions that record what takes more than one counter.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "swarmplan/common/agent_event_kind.h"
#include "swarmplan/common/types.h"
#include "swarmplan/planner/plan_types.h"

namespace swarmplan::swarm {

/// The kinds of the timeline and their names (common/agent_event_kind.h: the replay reads them).
using swarmplan::AgentEventKind;

/// When a counted event happened (the replay's timeline), written as enumName(kind).
struct AgentEvent {
  double t_s = 0.0;
  AgentEventKind kind = AgentEventKind::kDelayCheckFailure;
};

/// Counters for the run summary.
struct AgentStats {
  int replans = 0;        ///< plan calls
  int plan_failures = 0;  ///< plan calls without a trajectory (status != success)
  /// Successful plan calls whose trajectory is a waiting plan (source waiting: rests short of the local goal).
  int waiting_plans = 0;
  int late_plans = 0;            ///< plans that finished too late to reach A in time
  int delay_check_failures = 0;  ///< new trajectories dropped by the delay check
  int commits = 0;
  int published = 0;
  int replan_requests = 0;  ///< requestReplan() calls (e.g. the drone's map changed)
  int emergency_stops = 0;  ///< brakes committed (for an obstacle or a peer)
  int peer_brakes = 0;      ///< of which for a peer's executed trajectory (peer_brake)
  /// Brakes whose best candidate still came closer than separation_m to a held peer trajectory.
  int brakes_near_peer = 0;
  int give_ways = 0;  ///< steps aside for a waiting peer (give_way.h)
  int peers_flagged = 0;  ///< peers whose word was found at odds with what they do (peer_audit.h)
  /// Peer trajectories (committed and new ones) handed to the planner, summed over plan calls.
  std::int64_t planned_peer_trajectories = 0;
  std::vector<double> compute_ms;  ///< charged compute time of every plan call
  std::string last_failure;        ///< reason of the last failed plan
  /// Failed plan calls by class: a PlanStatus name, or the agent's own "off knot grid" and
  /// "leaves reach into a far peer". Sums to plan_failures.
  std::map<std::string, int> plan_failures_by_reason;
  /// Topological candidates of every plan call by verdict (index: planner::CandidateVerdict).
  std::array<int, planner::kVerdictCount> candidate_verdicts{};
  /// Delay check failures, emergency stops and give-ways, in time order.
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
  /// Measured with AgentOptions::cpu_clock (0 without one), whatever the compute model:
  double plan_cpu_ms = 0.0;         ///< thread CPU of every plan call, summed
  double delay_check_cpu_ms = 0.0;  ///< thread CPU of the delay check's tests (Alg. 3), summed
  int delay_check_tests = 0;        ///< received trajectories tested against a pending one
};

/// Appends the event and counts it (delay_check_failures, emergency_stops or give_ways).
void recordEvent(AgentStats* stats, TimeS t, AgentEventKind kind);
/// A finished plan call charged compute_s: counted, its compute and CPU time and its candidates'
/// verdicts added.
void recordPlanCall(AgentStats* stats, double compute_s, const planner::PlanResult& result);
/// A plan call without a trajectory to watch: counted in total and by class, text kept.
void recordPlanFailure(AgentStats* stats, const std::string& reason_class, std::string text);
/// The latency of a plausible message (negative ones recorded as 0); `negative`: the monitor's
/// count of negative latencies so far; `beyond_dc`: longer than the δ_DC in use.
void recordLatency(AgentStats* stats, double latency_s, std::size_t negative, bool beyond_dc);
/// The δ_DC now in use (final and largest).
void recordWindow(AgentStats* stats, double window_s);

}  // namespace swarmplan::swarm
