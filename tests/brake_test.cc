// The emergency brake against peers (docs/design.md, "The emergency brake"): the stop is chosen
// for clearance from the peers' trajectories, a received brake fails a pending trajectory whatever
// the danger set, and a drone that would hit a peer's brake too soon for a replan brakes too.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "agent_test_util.h"
#include "swarmplan/swarm/agent.h"
#include "swarmplan/swarm/brake.h"
#include "swarmplan/traj/trajectory_distance.h"

namespace swarmplan::swarm {
namespace {

using testing::StraightPlanner;
using traj::TrajectoryMsg;
using traj::UniformBspline;

const auto kFixed = testing::fixedCompute;
const auto options = testing::agentOptions;
const auto cruising = testing::cruisingAgent;

/// A peer flying north along x = x_line from y = -4 at t0 at 2 m/s (crosses y = 0 at t0 + 2).
UniformBspline crossing(double x_line, double t0) {
  std::vector<Vec3> q;
  for (int i = -1; i <= 55; ++i) q.emplace_back(x_line, -4.0 + 2.0 * 0.15 * i, 1.0);
  return UniformBspline(q, t0 - 0.15, 0.15);
}

TrajectoryMsg msgOf(const UniformBspline& s, int id, std::uint64_t seq, TrajectoryMsg::Kind kind,
                    double stamp) {
  return TrajectoryMsg::fromBspline(s, id, seq, kind, stamp, 0.2);
}

double clearance(const UniformBspline& a, const UniformBspline& b, double from) {
  return traj::minDistance(a, b, from, std::max(a.endTime(), b.endTime()) + 1.0);
}

TEST(Brake, ChoosesTheStopClearOfAPeerCrossingWherePlainBrakeRests) {
  StraightPlanner planner;
  Agent agent = cruising(&planner, options(DelayMode::kCdd));
  const double now = 3.0;
  const UniformBspline plain =
      brakeTrajectory(agent.committed(), now, agent.options().brake_decel_mps2);
  const Vec3 plain_rest = plain.position(plain.endTime());
  // A peer crosses the line of travel 0.1 m short of where the plain brake rests, 2 s from now.
  const UniformBspline peer = crossing(plain_rest.x() - 0.1, now);
  (void)agent.step(now, std::vector{msgOf(peer, 1, 1, TrajectoryMsg::Kind::kCommitted, now)});
  ASSERT_LT(clearance(plain, peer, now), 0.2);
  // Unsafe just late enough that the plain brake would not rest before it: a brake is due.
  const double t_unsafe = plain.restTime() + agent.options().brake_reaction_s - 0.01;
  const UniformBspline before = agent.committed();
  ASSERT_TRUE(agent.onTrajectoryUnsafe(now, t_unsafe));
  const UniformBspline& b = agent.committed();
  // The map allows ~0.25 m beyond the plain stop: the best stop there (one knot later) doubles
  // the clearance; still short of the separation, so it is counted as a brake near a peer.
  const double d = clearance(b, peer, now);
  EXPECT_GT(d, clearance(plain, peer, now) + 0.1);
  EXPECT_EQ(agent.stats().brakes_near_peer, d < agent.options().separation_m ? 1 : 0);
  // It rests no further along than the committed trajectory was known safe.
  double safe_m = 0.0, brake_m = 0.0;
  for (double t = now; t < t_unsafe - agent.options().brake_reaction_s; t += 0.01) {
    safe_m += (before.position(t + 0.01) - before.position(t)).norm();
  }
  for (double t = now; t < b.endTime(); t += 0.01) {
    brake_m += (b.position(t + 0.01) - b.position(t)).norm();
  }
  EXPECT_LE(brake_m, safe_m + 0.02);
  EXPECT_LT(b.velocity(b.endTime()).norm(), 1e-9);
  // Published as a brake.
  const auto out = agent.step(now + 0.01, {});
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.front().kind, TrajectoryMsg::Kind::kBrake);
}

TEST(Brake, WithoutPeersThePlainBrakeIsKept) {
  StraightPlanner planner;
  Agent agent = cruising(&planner, options(DelayMode::kCdd));
  const double now = 3.0;
  const UniformBspline plain =
      brakeTrajectory(agent.committed(), now, agent.options().brake_decel_mps2);
  ASSERT_TRUE(agent.onTrajectoryUnsafe(now, now + 0.3));
  for (double t = now; t <= plain.endTime() + 0.5; t += 0.01) {
    EXPECT_LT((agent.committed().position(t) - plain.position(t)).norm(), 1e-12) << t;
  }
}

/// Steps an agent from rest until its first `new` trajectory is under the delay check.
void untilDelayCheck(Agent* agent, double* t) {
  for (; *t < 2.0; *t += 0.01) {
    (void)agent->step(*t, {});
    if (agent->phase() == AgentPhase::kDelayCheck) return;
  }
  FAIL() << "no delay check";
}

TEST(Brake, AReceivedBrakeFailsAPendingTrajectoryOutsideTheDangerSet) {
  for (const auto kind : {TrajectoryMsg::Kind::kCommitted, TrajectoryMsg::Kind::kBrake}) {
    StraightPlanner planner;
    AgentOptions o = options(DelayMode::kCdd);
    o.delay_check.t_max_s = 0.0;  // x_max = 0: Alg. 2's end-point danger set is empty
    o.delay_check.danger_set = DangerSet::kEndpoints;
    Agent agent(o, Vec3(0, 0, 1), 0.0, &planner, kFixed);
    double t = 0.0;
    untilDelayCheck(&agent, &t);
    // A peer at rest on the pending trajectory's line, far enough ahead that flying on is not
    // an emergency (a replan has time).
    const UniformBspline parked(std::vector<Vec3>(4, Vec3(5, 0, 1)), t, 0.15);
    t += 0.01;
    (void)agent.step(t, std::vector{msgOf(parked, 1, 1, kind, t)});
    for (int k = 0; k < 30; ++k) (void)agent.step(t += 0.01, {});
    SCOPED_TRACE(toString(kind));
    // The committed message is not watched (cdd, empty danger set); the brake fails the check.
    EXPECT_EQ(agent.stats().delay_check_failures, kind == TrajectoryMsg::Kind::kBrake ? 1 : 0);
    EXPECT_EQ(agent.stats().peer_brakes, 0);
  }
}

TEST(Brake, ADroneThatWouldHitAPeersBrakeTooSoonBrakesToo) {
  for (const DelayMode mode : {DelayMode::kCdd, DelayMode::kAll, DelayMode::kNone}) {
    for (const bool enabled : {true, false}) {
      StraightPlanner planner;
      AgentOptions o = options(mode);
      o.peer_brake = enabled;
      Agent agent = cruising(&planner, o);
      const double now = 3.0;
      const Vec3 at = agent.committed().position(now);
      ASSERT_NEAR(agent.committed().velocity(now).norm(), 1.0, 0.02);
      // A peer's brake leaves it at rest 0.7 m ahead on the line of travel: the drones would
      // touch in ~0.25 s, before any replan (point A ~0.3 s ahead) could take over.
      const UniformBspline stopped(std::vector<Vec3>(4, at + Vec3(0.7, 0, 0)), now, 0.15);
      const UniformBspline fly_on = agent.committed();
      const auto out =
          agent.step(now, std::vector{msgOf(stopped, 1, 1, TrajectoryMsg::Kind::kBrake, now)});
      SCOPED_TRACE(::testing::Message() << toString(mode) << " peer_brake " << enabled);
      const bool expect = enabled && mode != DelayMode::kNone;
      EXPECT_EQ(agent.stats().peer_brakes, expect ? 1 : 0);
      EXPECT_EQ(agent.stats().emergency_stops, expect ? 1 : 0);
      if (expect) {
        EXPECT_GT(clearance(agent.committed(), stopped, now),
                  clearance(fly_on, stopped, now) + 0.2);
        // Published in the same step, before anything else.
        ASSERT_FALSE(out.empty());
        EXPECT_EQ(out.front().kind, TrajectoryMsg::Kind::kBrake);
      }
    }
  }
}

TEST(Brake, ThePeerWatchWidensEachPeerByItsClockDisagreement) {
  // A peer's brake leaves it at rest 1 m ahead and 0.6 m beside the line of travel: clear of the
  // radii sum plus brake_margin_m (0.45 m). Its clock is known to 50 ms (widening 0.1 m: still
  // clear), to 200 ms (0.4 m) or not at all (the limit, 250 ms: 0.5 m): then the peer may be
  // that much closer than its stamps say, and the watch brakes.
  for (const double rtt_s : {0.1, 0.4, -1.0}) {
    StraightPlanner planner;
    Agent agent = cruising(&planner, options(DelayMode::kCdd));
    const double now = 3.0;
    if (rtt_s > 0.0) testing::measurePeer(&agent, now - rtt_s - 0.01, rtt_s);
    const Vec3 at = agent.committed().position(now);
    const UniformBspline stopped(std::vector<Vec3>(4, at + Vec3(1.0, 0.6, 0)), now, 0.15);
    (void)agent.step(now, std::vector{msgOf(stopped, 1, 1, TrajectoryMsg::Kind::kBrake, now)});
    for (int k = 1; k <= 30; ++k) (void)agent.step(now + 0.01 * k, {});
    SCOPED_TRACE(::testing::Message() << "round trip " << rtt_s << " s, widening "
                                      << agent.clockWidenM(1) << " m");
    EXPECT_NEAR(agent.clockWidenM(1), rtt_s > 0.0 ? rtt_s : 0.5, 1e-6);
    EXPECT_EQ(agent.stats().peer_brakes, rtt_s == 0.1 ? 0 : 1);
  }
}

TEST(Brake, APeerFarEnoughAheadOnlyCallsForAReplan) {
  StraightPlanner planner;
  Agent agent = cruising(&planner, options(DelayMode::kCdd));
  const double now = 3.0;
  const Vec3 at = agent.committed().position(now);
  const UniformBspline stopped(std::vector<Vec3>(4, at + Vec3(3.0, 0, 0)), now, 0.15);
  (void)agent.step(now, std::vector{msgOf(stopped, 1, 1, TrajectoryMsg::Kind::kBrake, now)});
  EXPECT_EQ(agent.stats().peer_brakes, 0);
  EXPECT_EQ(agent.stats().emergency_stops, 0);
}

}  // namespace
}  // namespace swarmplan::swarm
