#include "swarmplan/swarm/agent_options.h"

#include <algorithm>

namespace swarmplan::swarm {

// The store's range rule from the agent's own limits (peer_store.h): on when peers re-publish
// their committed trajectories and a delay check fails only on a real conflict (the paper's
// "any publication fails" rule watches peers by their end points, not by what they reach).
PeerStoreOptions peerStoreOptions(const AgentOptions& o) {
  PeerStoreOptions p = o.peers;
  PeerRangeOptions& r = p.range;
  if (!r.enabled) return p;
  if (o.republish_period_s <= 0.0 || o.delay_check.rule != DelayCheckRule::kConflict) {
    r.enabled = false;
    return p;
  }
  PeerReachInputs in;
  in.v_max_mps = o.v_max_mps;
  in.plan_reach_m = 2.0 * o.horizon_m;  // startPlan's reach_m, enforced in finishPlan
  in.republish_period_s = o.republish_period_s;
  in.max_window_s =
      std::max(o.delay_check.window_s, o.adaptive.enabled ? o.adaptive.max_window_s : 0.0);
  in.plan_budget_s = o.plan_budget_s;
  in.knot_span_s = o.knot_span_s;
  r.inputs = in;
  if (r.reach_m <= 0.0) r.reach_m = peerReachM(in);  // > 0: set by the caller (tests)
  // Conflicts are judged at separation_m, collisions at the radii sum plus brake_margin_m, the
  // brake's clearance is enough at separation_m + 0.1: beyond all of them, with a margin.
  if (r.margin_m <= 0.0) {
    r.margin_m = std::max(o.separation_m, o.radius_m + o.brake_margin_m) + 0.2;
  }
  return p;
}

std::map<int, Vec3> missionGoals(const AgentOptions& o) {
  std::map<int, Vec3> goals = o.peer_goals;
  goals[o.id] = o.goal;
  return goals;
}

OutboxOptions outboxOptions(const AgentOptions& o) {
  return {o.id, o.radius_m, o.history_s, o.republish_period_s};
}

BrakeOptions brakeOptions(const AgentOptions& o) {
  return {o.brake_decel_mps2, o.brake_reaction_s, o.separation_m, o.radius_m, o.brake_margin_m};
}

}  // namespace swarmplan::swarm
