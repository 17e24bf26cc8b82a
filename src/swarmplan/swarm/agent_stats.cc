#include "swarmplan/swarm/agent_stats.h"

#include <algorithm>
#include <utility>

namespace swarmplan::swarm {

void recordEvent(AgentStats* stats, TimeS t, AgentEventKind kind) {
  switch (kind) {
    case AgentEventKind::kDelayCheckFailure:
      ++stats->delay_check_failures;
      break;
    case AgentEventKind::kEmergencyStop:
      ++stats->emergency_stops;
      break;
    case AgentEventKind::kGiveWay:
      ++stats->give_ways;
      break;
    case AgentEventKind::kPeerFlagged:
      ++stats->peers_flagged;
      break;
  }
  stats->events.push_back({t, kind});
}

void recordPlanCall(AgentStats* stats, double compute_s, const planner::PlanResult& result) {
  ++stats->replans;
  stats->compute_ms.push_back(compute_s * 1e3);
  stats->plan_cpu_ms += result.timing.cpu_ms;
  const auto verdicts = planner::verdictCounts(result);
  for (std::size_t v = 0; v < verdicts.size(); ++v) stats->candidate_verdicts[v] += verdicts[v];
}

void recordPlanFailure(AgentStats* stats, const std::string& reason_class, std::string text) {
  ++stats->plan_failures;
  ++stats->plan_failures_by_reason[reason_class];
  stats->last_failure = std::move(text);
}

void recordLatency(AgentStats* stats, double latency_s, std::size_t negative, bool beyond_dc) {
  stats->negative_latencies = static_cast<int>(negative);
  stats->latency_ms.push_back(std::max(0.0, latency_s) * 1e3);
  if (beyond_dc) ++stats->late_beyond_dc;
}

void recordWindow(AgentStats* stats, double window_s) {
  stats->delta_dc_final_ms = window_s * 1e3;
  stats->delta_dc_max_ms = std::max(stats->delta_dc_max_ms, stats->delta_dc_final_ms);
}

}  // namespace swarmplan::swarm
