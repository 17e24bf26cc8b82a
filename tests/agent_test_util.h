// What the Agent tests share: the options of a drone flying east to (10, 0, 1) with a 0.15 s
// delay check and knot span, a fixed 10 ms compute charge, and that drone cruising by t = 3 s.
#pragma once

#include "straight_planner.h"
#include "swarmplan/swarm/agent.h"

namespace swarmplan::testing {

inline swarm::AgentOptions agentOptions(swarm::DelayMode mode) {
  swarm::AgentOptions o;
  o.id = 0;
  o.goal = Vec3(10, 0, 1);
  o.delay_check.mode = mode;
  o.delay_check.window_s = 0.15;
  o.knot_span_s = 0.15;
  return o;
}

inline double fixedCompute(const planner::PlanResult& /*result*/) { return 0.01; }

/// An agent with `o` from rest at (0, 0, 1), stepped every 10 ms to t = 3 s: with the
/// StraightPlanner it cruises east at 1 m/s on y = 0, z = 1.
inline swarm::Agent cruisingAgent(StraightPlanner* planner, const swarm::AgentOptions& o) {
  swarm::Agent agent(o, Vec3(0, 0, 1), 0.0, planner, fixedCompute);
  for (int k = 0; k <= 300; ++k) (void)agent.step(k * 0.01, {});
  return agent;
}

}  // namespace swarmplan::testing
