// What an agent's timeline records (AgentStats::events in swarm/agent_stats.h), with the names
// the run summaries write ("events": [{t, kind}]) and the replay reads back (viz/replay_data.h).
// It sits in common because the two readers are in different layers: swarm writes the events,
// viz (which does not depend on swarm) reads them.
#pragma once

#include <array>

#include "swarmplan/common/enum_names.h"

namespace swarmplan {

enum class AgentEventKind {
  kDelayCheckFailure,  ///< a new trajectory dropped by the delay check
  kEmergencyStop,      ///< a brake committed (for an obstacle or a peer)
  kGiveWay,            ///< a step aside for a waiting peer (swarm/give_way.h)
  kPeerFlagged,        ///< a peer's word found at odds with what it does (swarm/peer_audit.h)
};

template <>
struct EnumNames<AgentEventKind> {
  static constexpr std::array table{
      NamedValue{AgentEventKind::kDelayCheckFailure, "delay_check_failure"},
      NamedValue{AgentEventKind::kEmergencyStop, "emergency_stop"},
      NamedValue{AgentEventKind::kGiveWay, "give_way"},
      NamedValue{AgentEventKind::kPeerFlagged, "peer_flagged"}};
};

}  // namespace swarmplan
