// What the Agent tests share: the options of a drone flying east to (10, 0, 1) with a 0.15 s
// delay check and knot span, a fixed 10 ms compute charge, and that drone cruising by t = 3 s.
#pragma once

#include <gtest/gtest.h>

#include <vector>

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

/// Gives `agent` one clock sample of peer 1 (offset 0, round trip `rtt_s`, no hold), starting at
/// `now`: its bound is rtt_s / 2 (d_min 0), so its clock widening v_max rtt_s / 2.
inline void measurePeer(swarm::Agent* agent, double now, double rtt_s) {
  const auto sent = agent->clockStep(now, {});
  ASSERT_FALSE(sent.empty());
  const swarm::ClockMsg& ping = sent.front();
  ASSERT_EQ(ping.kind, swarm::ClockMsg::Kind::kPing);
  const double t2 = ping.t1_s + 0.5 * rtt_s;
  const swarm::ClockMsg pong{swarm::ClockMsg::Kind::kPong, 1, agent->options().id, ping.seq,
                             ping.t1_s, t2, t2};
  (void)agent->clockStep(ping.t1_s + rtt_s, std::vector{pong});
  ASSERT_TRUE(agent->clockSync().estimate(1).has_value());
}

}  // namespace swarmplan::testing
