// What a drone accepts from the radio (issues 14 and 16): the validator's every reason, the
// roster, the (stamp, seq) order attacked by a spoofer, the per-sender rate limit, the
// latency-aware δ_DC, idempotent re-publication and loss recovery (configured from a scenario
// and flown: inbound_sim_test.cc; the DDS recorder's check: inbound_recorder_test.cc).
#include <gtest/gtest.h>

#include "straight_planner.h"

#include <optional>

#include <cmath>
#include <limits>

#include "swarmplan/swarm/agent.h"
#include "swarmplan/swarm/latency_monitor.h"
#include "swarmplan/swarm/message_check.h"
#include "swarmplan/swarm/peer_store.h"

namespace swarmplan::swarm {
namespace {

using traj::TrajectoryMsg;
using V = MessageVerdict;

/// A peer flying +x at 1 m/s from `from`, starting at `stamp`.
TrajectoryMsg moving(int id, std::uint64_t seq, double stamp, const Vec3& from = Vec3(0, 0, 1)) {
  std::vector<Vec3> q;
  for (int i = 0; i < 10; ++i) q.push_back(from + Vec3(0.15 * i, 0, 0));
  const traj::UniformBspline s(q, stamp, 0.15);
  return TrajectoryMsg::fromBspline(s, id, seq, TrajectoryMsg::Kind::kCommitted, stamp, 0.2);
}

MessageCheckOptions checkOptions() {
  MessageCheckOptions o;
  o.roster = {0, 1, 2};
  o.bounds_min = Vec3(-10, -10, 0);
  o.bounds_max = Vec3(10, 10, 2);
  o.v_max_mps = 2.0;
  o.a_max_mps2 = 2.0;
  return o;
}

TEST(MessageCheck, EveryReason) {
  const MessageCheckOptions o = checkOptions();
  const double now = 10.0;
  const TrajectoryMsg good = moving(1, 1, now);
  EXPECT_EQ(checkMessage(good, 0, now, o), V::kAccepted);
  EXPECT_EQ(checkMessage(good, 1, now, o), V::kOwnId);
  EXPECT_EQ(checkMessage(moving(7, 1, now), 0, now, o), V::kNotInRoster);
  EXPECT_EQ(checkMessage(moving(-1, 1, now), 0, now, o), V::kNotInRoster);
  auto m = good;
  m.control_points[3].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(checkMessage(m, 0, now, o), V::kNonFinite);
  m = good;
  m.degree = 5;
  EXPECT_EQ(checkMessage(m, 0, now, o), V::kMalformed);
  m = good;
  m.control_points[4] = Vec3(1e308, 0, 1);  // finite, far outside (the DDS finding)
  EXPECT_EQ(checkMessage(m, 0, now, o), V::kOutOfBounds);
  m = good;
  for (int i = 0; i < 10; ++i) m.control_points[i] = Vec3(-9 + 1.5 * i, 0, 1);  // 10 m/s
  EXPECT_EQ(checkMessage(m, 0, now, o), V::kTooFast);
  m = good;
  m.control_points[5].y() += 0.5;  // a kink: ~20 m/s^2 at ~1 m/s
  EXPECT_EQ(checkMessage(m, 0, now, o), V::kTooAgile);
  m = good;
  m.stamp_s = now + 1.0;
  EXPECT_EQ(checkMessage(m, 0, now, o), V::kStampInFuture);
  m = good;
  m.stamp_s = now - 1e12;  // the DDS finding
  EXPECT_EQ(checkMessage(m, 0, now, o), V::kStampTooOld);
  m = good;
  m.start_time_s = now + 100.0;
  EXPECT_EQ(checkMessage(m, 0, now, o), V::kStartOutOfWindow);
  m.start_time_s = now - 100.0;
  EXPECT_EQ(checkMessage(m, 0, now, o), V::kStartOutOfWindow);
  // Names for every value (the summary's keys).
  for (int v = 0; v < kMessageVerdictCount; ++v) {
    EXPECT_NE(toString(static_cast<V>(v)), "?");
  }
}

TEST(MessageCheck, OrderAndSeqJump) {
  const MessageCheckOptions o = checkOptions();
  SenderRecord r;
  EXPECT_EQ(checkOrder(r, moving(1, 5, 1.0), o), V::kAccepted);  // first contact
  recordAccepted(r, moving(1, 5, 1.0));
  EXPECT_EQ(checkOrder(r, moving(1, 5, 1.0), o), V::kStale);     // duplicate
  EXPECT_EQ(checkOrder(r, moving(1, 4, 0.9), o), V::kStale);     // older
  EXPECT_EQ(checkOrder(r, moving(1, 6, 1.0), o), V::kAccepted);  // same stamp, next seq
  EXPECT_EQ(checkOrder(r, moving(1, 5 + o.max_seq_jump + 1, 1.1), o), V::kSeqJump);
  EXPECT_EQ(checkOrder(r, moving(1, 1, 1.1), o), V::kAccepted);  // restarted sender
}

TEST(PeerStoreInbound, RosterOnly) {
  PeerStoreOptions po;
  po.check = checkOptions();
  PeerStore store(0, po);
  EXPECT_EQ(store.insert(moving(5, 1, 0.0), 0.0), std::optional<std::string>("not_in_roster"));
  EXPECT_FALSE(store.insert(moving(2, 1, 0.0), 0.0).has_value());
  EXPECT_EQ(store.peerIds(), std::vector<int>{2});
  EXPECT_EQ(store.rejectedByReason().at("not_in_roster"), 1);
}

TEST(PeerStoreInbound, SpooferCannotSilenceTheRealDrone) {
  PeerStoreOptions po;
  po.check = checkOptions();
  PeerStore store(0, po);
  ASSERT_TRUE(store.accept(moving(1, 3, 1.0), 1.05).accepted());
  // A spoofer with drone 1's id: sequence 2^62, then a stamp 1e12 s in the past.
  EXPECT_EQ(store.accept(moving(1, std::uint64_t{1} << 62, 1.1), 1.1).verdict, V::kSeqJump);
  auto old = moving(1, 4, 1.1);
  old.stamp_s = 1.1 - 1e12;
  EXPECT_EQ(store.accept(old, 1.1).verdict, V::kStampTooOld);
  // The real drone's next messages are accepted.
  EXPECT_TRUE(store.accept(moving(1, 4, 1.2), 1.25).accepted());
  EXPECT_TRUE(store.accept(moving(1, 5, 1.3), 1.35).accepted());

  // A spoofed first contact with sequence 2^62 does not silence the real drone either.
  PeerStore fresh(0, po);
  ASSERT_TRUE(fresh.accept(moving(2, std::uint64_t{1} << 62, 2.0), 2.0).accepted());
  EXPECT_TRUE(fresh.accept(moving(2, 1, 2.05), 2.1).accepted());
  EXPECT_TRUE(fresh.accept(moving(2, 2, 2.15), 2.2).accepted());

  // The most a spoofed stamp can do: its stamp is at most max_future_stamp_s ahead of now, so
  // the real drone's messages are stale for at most that long.
  PeerStore ahead(0, po);
  ASSERT_TRUE(ahead.accept(moving(1, 1, 3.0), 3.0).accepted());
  ASSERT_TRUE(ahead.accept(moving(1, 2, 3.0 + 0.49), 3.0).accepted());
  EXPECT_EQ(ahead.accept(moving(1, 3, 3.1), 3.1).verdict, V::kStale);
  EXPECT_TRUE(ahead.accept(moving(1, 4, 3.5), 3.5).accepted());
}

TEST(PeerStoreInbound, RateLimitPerSender) {
  PeerStoreOptions po;
  po.check = checkOptions();
  po.check.burst = 5;
  po.check.rate_per_s = 10;
  PeerStore store(0, po);
  std::uint64_t seq = 0;
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(store.accept(moving(1, ++seq, 1.0), 1.0).accepted()) << i;
  }
  EXPECT_EQ(store.accept(moving(1, ++seq, 1.0), 1.0).verdict, V::kRateLimited);
  EXPECT_TRUE(store.accept(moving(2, 1, 1.0), 1.0).accepted());      // another sender's own bucket
  EXPECT_TRUE(store.accept(moving(1, ++seq, 1.1), 1.1).accepted());  // 0.1 s: one token back
  EXPECT_EQ(store.accept(moving(1, ++seq, 1.1), 1.1).verdict, V::kRateLimited);
  EXPECT_EQ(store.rejectedByReason().at("rate_limited"), 2);
}

TEST(PeerStoreInbound, SameFromIgnoresHistoryAndRestExtension) {
  const traj::UniformBspline a = moving(1, 1, 0.0).toBspline();
  std::vector<Vec3> q = a.controlPointVector();
  q.push_back(q.back());
  q.push_back(q.back());
  q.push_back(q.back());
  const traj::UniformBspline rest(q, 0.0, 0.15);  // a at rest at its end, then more rest
  q.insert(q.end(), 3, q.back());
  const traj::UniformBspline rest_longer(q, 0.0, 0.15);
  EXPECT_TRUE(sameFrom(rest, rest_longer, 0.5));
  EXPECT_TRUE(sameFrom(rest_longer, rest, 0.5));
  std::vector<Vec3> trimmed_q(q.begin() + 2, q.end());
  EXPECT_TRUE(sameFrom(rest_longer, traj::UniformBspline(trimmed_q, 0.3, 0.15), 0.8));
  q[7].y() += 0.1;
  EXPECT_FALSE(sameFrom(rest_longer, traj::UniformBspline(q, 0.0, 0.15), 0.5));
  EXPECT_FALSE(sameFrom(a, rest, 0.5));  // a does not end at rest: extending changes it
}

TEST(LatencyMonitor, QuantilePlusMarginBoundedNeverBelowConfigured) {
  AdaptiveDelayOptions o;
  o.enabled = true;
  LatencyMonitor m(o, 0.1);
  EXPECT_DOUBLE_EQ(m.windowS(), 0.1);                     // nothing observed
  for (int i = 0; i <= 60; ++i) m.add(0.08 + 0.001 * i);  // 80..140 ms
  EXPECT_NEAR(m.quantileS(0.99), 0.1394, 1e-3);
  EXPECT_NEAR(m.windowS(), 0.1394 + 0.05, 1e-3);
  for (int i = 0; i < 300; ++i) m.add(5.0);  // a broken link: bounded above
  EXPECT_DOUBLE_EQ(m.windowS(), 1.0);
  for (int i = 0; i < 300; ++i) m.add(0.01);  // a fast link: back to the configured value
  EXPECT_DOUBLE_EQ(m.windowS(), 0.1);
  m.add(-0.5);  // clock offset: clamped and counted
  EXPECT_EQ(m.negative(), 1u);
  EXPECT_DOUBLE_EQ(m.windowS(), 0.1);
  o.enabled = false;
  LatencyMonitor off(o, 0.1);
  for (int i = 0; i < 10; ++i) off.add(0.3);
  EXPECT_DOUBLE_EQ(off.windowS(), 0.1);
  // A configured window well above the latency is kept: the rule does not trigger.
  o.enabled = true;
  LatencyMonitor wide(o, 0.15);
  for (int i = 0; i < 10; ++i) wide.add(0.1 + 0.002 * (i % 2));
  EXPECT_DOUBLE_EQ(wide.windowS(), 0.15);
}

using testing::StraightPlanner;

AgentOptions agentOptions(int id, const Vec3& goal) {
  AgentOptions o;
  o.id = id;
  o.goal = goal;
  o.delay_check.mode = DelayMode::kAll;
  o.delay_check.window_s = 0.15;
  o.knot_span_s = 0.15;
  o.replan_period_s = 10.0;  // one plan in these tests
  // No clock exchange runs here: the clocks agree exactly, so a peer not measured is not widened
  // (else every window grows by the limit; clock_sync_test.cc and agent_test.cc test that).
  o.clock.offset_limit_s = 0.0;
  return o;
}

const auto kFixed = [](const planner::PlanResult&) { return 0.01; };

TEST(AgentInbound, WindowChangesOnlyBetweenPlans) {
  StraightPlanner planner;
  AgentOptions o = agentOptions(0, Vec3(10, 0, 1));
  o.adaptive.enabled = true;
  o.replan_period_s = 1.0;
  Agent agent(o, Vec3(0, 0, 1), 0.0, &planner, kFixed);
  std::vector<TrajectoryMsg> out;
  std::uint64_t seq = 0;
  double new_at = -1, committed_at = -1;
  for (int k = 0; k <= 60; ++k) {
    const double t = k * 0.01;
    std::vector<TrajectoryMsg> inbox;
    // From t = 0.05 (under the first check) a far peer's messages arrive 300 ms late.
    if (k >= 5 && k % 5 == 0) inbox.push_back(moving(1, ++seq, t - 0.3, Vec3(0, 8, 1)));
    for (auto& m : agent.step(t, inbox)) {
      if (m.kind == TrajectoryMsg::Kind::kNew && new_at < 0) new_at = t;
      if (m.kind == TrajectoryMsg::Kind::kCommitted && new_at >= 0 && committed_at < 0) {
        committed_at = t;
      }
    }
  }
  // The first plan keeps the window it started with.
  EXPECT_NEAR(committed_at - new_at, 0.15, 0.011);
  EXPECT_GT(agent.stats().late_beyond_dc, 0);
  // Between plans the window became the latency's quantile plus the margin.
  EXPECT_NEAR(agent.delayCheck().windowS(), 0.35, 1e-6);
  EXPECT_NEAR(agent.stats().delta_dc_max_ms, 350.0, 1e-3);
  // The second plan is checked with it.
  double new2 = -1, committed2 = -1;
  for (int k = 61; k <= 250; ++k) {
    const double t = k * 0.01;
    for (auto& m : agent.step(t, {})) {
      if (m.kind == TrajectoryMsg::Kind::kNew && new2 < 0) new2 = t;
      if (m.kind == TrajectoryMsg::Kind::kCommitted && new2 >= 0 && committed2 < 0) committed2 = t;
    }
  }
  ASSERT_GT(new2, 0.0);
  EXPECT_NEAR(committed2 - new2, 0.35, 0.011);
}

TEST(AgentInbound, UnchangedRepublicationDoesNotFailTheCheck) {
  StraightPlanner planner;
  AgentOptions o = agentOptions(0, Vec3(10, 0, 1));
  o.delay_check.rule = DelayCheckRule::kPublication;  // any new trajectory fails it
  Agent agent(o, Vec3(0, 0, 1), 0.0, &planner, kFixed);
  const TrajectoryMsg peer = moving(1, 1, 0.0, Vec3(0, 8, 1));
  agent.step(0.0, std::vector<TrajectoryMsg>{peer});  // known before the plan starts
  auto again = peer;  // the same trajectory re-published under the check
  again.seq = 2;
  again.stamp_s = 0.05;
  agent.step(0.05, std::vector<TrajectoryMsg>{again});
  for (int k = 6; k <= 40; ++k) agent.step(k * 0.01, {});
  EXPECT_EQ(agent.stats().delay_check_failures, 0);
  EXPECT_EQ(agent.stats().unchanged_received, 1);
  // A changed one, published as a new trajectory, does fail it.
  Agent second(o, Vec3(0, 0, 1), 0.0, &planner, kFixed);
  second.step(0.0, std::vector<TrajectoryMsg>{peer});
  auto changed = moving(1, 2, 0.05, Vec3(0, 7, 1));
  changed.kind = TrajectoryMsg::Kind::kNew;
  second.step(0.05, std::vector<TrajectoryMsg>{changed});
  for (int k = 6; k <= 40; ++k) second.step(k * 0.01, {});
  EXPECT_EQ(second.stats().delay_check_failures, 1);
}

TEST(AgentInbound, LostCommittedMessageRecoveredWithinOnePeriod) {
  StraightPlanner planner_a, planner_b;
  AgentOptions oa = agentOptions(0, Vec3(10, 0, 1));
  AgentOptions ob = agentOptions(1, Vec3(-10, 6, 1));
  oa.republish_period_s = ob.republish_period_s = 0.5;
  Agent a(oa, Vec3(0, 0, 1), 0.0, &planner_a, kFixed);
  Agent b(ob, Vec3(0, 6, 1), 0.0, &planner_b, kFixed);
  // A's messages reach B 20 ms later, except A's first `committed` (its commit after the check).
  std::vector<std::pair<double, TrajectoryMsg>> in_flight;
  double dropped_at = -1.0, recovered_at = -1.0;
  for (int k = 0; k <= 150; ++k) {
    const double t = k * 0.01;
    for (auto& m : a.step(t, {})) {
      if (m.kind == TrajectoryMsg::Kind::kCommitted && dropped_at < 0 && a.stats().commits == 1) {
        dropped_at = t;
        continue;  // lost
      }
      in_flight.emplace_back(t + 0.02, m);
    }
    std::vector<TrajectoryMsg> due;
    std::erase_if(in_flight, [&](const auto& f) {
      if (f.first > t + 1e-9) return false;
      due.push_back(f.second);
      return true;
    });
    (void)b.step(t, due);
    const auto entries = b.peers().entries(0);
    if (dropped_at >= 0 && recovered_at < 0 && entries.size() == 1 &&
        entries[0]->msg.kind == TrajectoryMsg::Kind::kCommitted &&
        sameFrom(a.committed(), entries[0]->traj, t)) {
      recovered_at = t;
    }
  }
  ASSERT_GT(dropped_at, 0.0);
  ASSERT_GT(recovered_at, 0.0) << "B never got A's committed trajectory";
  EXPECT_LE(recovered_at - dropped_at, 0.5 + 0.02 + 0.011);
  EXPECT_GE(a.stats().republished, 1);
  // Without re-publication B keeps A's pending `new` until its time-to-live, never the commit.
  oa.republish_period_s = 0.0;
  Agent a2(oa, Vec3(0, 0, 1), 0.0, &planner_a, kFixed);
  PeerStore b2(1, {});
  bool dropped = false;
  for (int k = 0; k <= 150; ++k) {
    for (auto& m : a2.step(k * 0.01, {})) {
      if (m.kind == TrajectoryMsg::Kind::kCommitted && !dropped && a2.stats().commits == 1) {
        dropped = true;
        continue;
      }
      (void)b2.insert(m, k * 0.01);
    }
  }
  // (B holds A's hover announced at t = 0 and the pending `new`, never the commit.)
  for (const auto* e : b2.entries(0)) {
    EXPECT_FALSE(e->msg.kind == TrajectoryMsg::Kind::kCommitted &&
                 sameFrom(a2.committed(), e->traj, 1.5));
  }
}

}  // namespace
}  // namespace swarmplan::swarm

namespace swarmplan::swarm {
namespace {

TEST(SameFrom, LaterTrajectoryStartingAfterTheEarlierEnds) {
  // Regression (ASan, Eigen's bounds assert): b starts after a's last knot. It is the same
  // trajectory from t on only if it rests at a's end point.
  const traj::UniformBspline a(std::vector<Vec3>(4, Vec3(1, 2, 1)), 0.0, 0.15);
  const traj::UniformBspline rest(std::vector<Vec3>(4, Vec3(1, 2, 1)), 3.0, 0.15);
  const traj::UniformBspline moved(std::vector<Vec3>(4, Vec3(5, 2, 1)), 3.0, 0.15);
  EXPECT_TRUE(sameFrom(a, rest, 3.2));
  EXPECT_FALSE(sameFrom(a, moved, 3.2));
}

}  // namespace
}  // namespace swarmplan::swarm
