// The peer audit (swarm/peer_audit.h) on constructed inputs: states against the committed
// trajectory, a peer resting on another drone's goal, this drone's goal blocked; and the Agent's
// side of it (flag counted and on the timeline).
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "agent_test_util.h"
#include "swarmplan/swarm/peer_audit.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::swarm {
namespace {

using traj::TrajectoryMsg;
using traj::UniformBspline;

/// Peer 1 flying from (0, 0, 1) to (5, 0, 1) from t = 0, at rest at its ends.
UniformBspline peerLine() {
  traj::PathFitOptions fit;
  fit.nominal_speed_mps = 1.0;
  fit.knot_span_s = 0.15;
  traj::KinematicState s;
  s.pos_m = Vec3(0, 0, 1);
  return traj::pathToBspline({Vec3(0, 0, 1), Vec3(5, 0, 1)}, s, 0.0, fit);
}

TrajectoryMsg restingMsg(int id, std::uint64_t seq, double stamp, const Vec3& at) {
  const UniformBspline s(std::vector<Vec3>(4, at), stamp, 0.15);
  return TrajectoryMsg::fromBspline(s, id, seq, TrajectoryMsg::Kind::kCommitted, stamp, 0.2);
}

const std::map<int, Vec3> kGoals = {{0, Vec3(10, 0, 1)}, {1, Vec3(0, 10, 1)}, {2, Vec3(0, -10, 1)}};

TEST(PeerAudit, StatesFarFromTheTrajectoryFlagThePeerAndStatesWithinItNever) {
  const UniformBspline line = peerLine();
  PeerAuditOptions o;  // bound 2 m, score 25
  PeerAudit honest(0, o, kGoals, 0.5);
  for (int k = 0; k < 2000; ++k) {  // 1.9 m off (within the bound) at every state
    const double t = 0.01 * k;
    honest.onState(1, t, line.position(t) + Vec3(0, 1.9, 0), &line, t);
  }
  EXPECT_FALSE(honest.flagged(1));
  EXPECT_TRUE(honest.flags().empty());

  PeerAudit liar(0, o, kGoals, 0.5);
  for (int k = 0; k < 24; ++k) liar.onState(1, 0.1 * k, Vec3(10, 0, 1), &line, 0.1 * k);
  EXPECT_FALSE(liar.flagged(1));  // 24 disagreeing states: not yet
  liar.onState(1, 2.4, Vec3(10, 0, 1), &line, 2.4);
  ASSERT_TRUE(liar.flagged(1));
  ASSERT_EQ(liar.flags().size(), 1u);
  EXPECT_EQ(liar.flags()[0].reason, PeerFlagReason::kDisagrees);
  EXPECT_DOUBLE_EQ(liar.flags()[0].since_s, 2.4);
  liar.onState(1, 2.5, Vec3(10, 0, 1), &line, 2.5);
  EXPECT_EQ(liar.flags().size(), 1u);  // flagged once, for good

  // Two writers taking turns (one true state, one false): each pair nets 0.75.
  PeerAudit turns(0, o, kGoals, 0.5);
  int states = 0;
  for (int k = 0; k < 100 && !turns.flagged(1); ++k) {
    const double t = 0.02 * k;
    turns.onState(1, t, line.position(t), &line, t);
    turns.onState(1, t, Vec3(10, 0, 1), &line, t);
    states += 2;
  }
  EXPECT_TRUE(turns.flagged(1));
  EXPECT_EQ(states, 2 * 33);  // 32 pairs give 24, the 33rd's false state 25

  // Nothing to compare: no trajectory, or a state older than the trajectory's start.
  PeerAudit none(0, o, kGoals, 0.5);
  const UniformBspline later(line.controlPoints(), 100.0, 0.15);
  for (int k = 0; k < 100; ++k) {
    none.onState(1, k, Vec3(50, 0, 1), nullptr, k);
    none.onState(1, k, Vec3(50, 0, 1), &later, k);  // stamps 0..99 < 100
  }
  EXPECT_FALSE(none.flagged(1));
}

TEST(PeerAudit, APeerRestingOnAnotherDronesGoalIsFlaggedAfterTheHoldTime) {
  PeerStore store(0, PeerStoreOptions{});
  ASSERT_FALSE(store.insert(restingMsg(2, 1, 0.0, kGoals.at(1)), 0.0));  // on drone 1's goal
  ASSERT_FALSE(store.insert(restingMsg(1, 1, 0.0, kGoals.at(1) + Vec3(0, 0, 0.2)), 0.0));
  PeerAuditOptions o;
  o.goal_hold_s = 20.0;
  PeerAudit audit(0, o, kGoals, 0.5);
  for (int k = 0; k <= 199; ++k) audit.update(store, 1.0 + 0.1 * k);  // 1.0 .. 20.9 s
  EXPECT_FALSE(audit.flagged(2));
  audit.update(store, 21.0);  // 20 s on drone 1's goal
  ASSERT_TRUE(audit.flagged(2));
  EXPECT_EQ(audit.flags().at(0).reason, PeerFlagReason::kHoldsAGoal);
  EXPECT_FALSE(audit.flagged(1));  // at rest on its own goal: parked, never flagged
  EXPECT_FALSE(audit.goalBlocked());  // neither is near drone 0's goal

  // Moving off before the hold time resets it.
  PeerStore moving(0, PeerStoreOptions{});
  ASSERT_FALSE(moving.insert(restingMsg(2, 1, 0.0, kGoals.at(1)), 0.0));
  PeerAudit reset(0, o, kGoals, 0.5);
  for (int k = 0; k <= 150; ++k) reset.update(moving, 1.0 + 0.1 * k);
  ASSERT_FALSE(moving.insert(restingMsg(2, 2, 16.0, Vec3(3, 3, 1)), 16.0));
  reset.update(moving, 16.1);
  ASSERT_FALSE(moving.insert(restingMsg(2, 3, 17.0, kGoals.at(1)), 17.0));
  for (int k = 0; k <= 100; ++k) reset.update(moving, 17.1 + 0.1 * k);  // 10 s back on it
  EXPECT_FALSE(reset.flagged(2));
}

TEST(PeerAudit, AGoalBlockedByARestingPeerIsReportedSinceItBegan) {
  PeerStore store(0, PeerStoreOptions{});
  PeerAudit audit(0, PeerAuditOptions{}, kGoals, 0.5);
  audit.update(store, 0.0);
  EXPECT_FALSE(audit.goalBlocked());
  // Peer 2 rests 0.4 m from drone 0's goal, within the 0.5 m separation, on its way (a jam, a
  // start): not blocking, that is for the liveness mechanisms.
  ASSERT_FALSE(store.insert(restingMsg(2, 1, 0.5, kGoals.at(0) + Vec3(0, 0.4, 0)), 0.5));
  audit.update(store, 0.9);
  EXPECT_FALSE(audit.goalBlocked());
  // Flagged (two writers claim it), it blocks from then on.
  audit.onTwoWriters(2, 1.0);
  for (int k = 0; k <= 50; ++k) audit.update(store, 1.0 + 0.1 * k);
  ASSERT_TRUE(audit.goalBlocked());
  EXPECT_EQ(audit.goalBlocked()->id, 2);
  EXPECT_DOUBLE_EQ(audit.goalBlocked()->since_s, 1.0);
  // It moves 0.6 m off (outside the separation): a gap of up to clear_s (2 s) keeps the block
  // and its start (two writers taking turns alternate what is held), a longer one ends it.
  ASSERT_FALSE(store.insert(restingMsg(2, 2, 7.0, kGoals.at(0) + Vec3(0, 0.6, 0)), 7.0));
  audit.update(store, 7.5);  // last seen blocking at 6.0
  ASSERT_TRUE(audit.goalBlocked());
  ASSERT_FALSE(store.insert(restingMsg(2, 3, 7.9, kGoals.at(0)), 7.9));
  audit.update(store, 7.9);
  ASSERT_TRUE(audit.goalBlocked());
  EXPECT_DOUBLE_EQ(audit.goalBlocked()->since_s, 1.0);
  ASSERT_FALSE(store.insert(restingMsg(2, 4, 9.0, kGoals.at(0) + Vec3(0, 0.6, 0)), 9.0));
  audit.update(store, 9.8);
  EXPECT_TRUE(audit.goalBlocked());
  audit.update(store, 10.0);  // clear for 2.1 s
  EXPECT_FALSE(audit.goalBlocked());
  // A trajectory that ends there blocks again, from then (no plan can end at the goal).
  ASSERT_FALSE(store.insert(restingMsg(2, 5, 11.0, kGoals.at(0)), 11.0));
  audit.update(store, 11.0);
  ASSERT_TRUE(audit.goalBlocked());
  EXPECT_DOUBLE_EQ(audit.goalBlocked()->since_s, 11.0);

  // An unflagged peer parked at its own goal 0.4 m from drone 0's blocks too (goals too close).
  const std::map<int, Vec3> close_goals = {{0, Vec3(0, 0, 1)}, {1, Vec3(0, 0.4, 1)}};
  PeerStore parked(0, PeerStoreOptions{});
  ASSERT_FALSE(parked.insert(restingMsg(1, 1, 0.0, Vec3(0, 0.4, 1)), 0.0));
  PeerAudit at_goal(0, PeerAuditOptions{}, close_goals, 0.5);
  at_goal.update(parked, 1.0);
  ASSERT_TRUE(at_goal.goalBlocked());
  EXPECT_EQ(at_goal.goalBlocked()->id, 1);
}

TEST(PeerAudit, TheAgentCountsAFlagAndPutsItOnTheTimeline) {
  testing::StraightPlanner planner(0.15);
  AgentOptions o = testing::agentOptions(DelayMode::kCdd);
  o.peer_goals = {{1, Vec3(0, 10, 1)}, {2, Vec3(0, -10, 1)}};
  o.audit.goal_hold_s = 2.0;
  Agent agent(o, Vec3(0, 0, 1), 0.0, &planner, testing::fixedCompute);
  // Peer 2 parks on drone 1's goal; peer 1 publishes states far from its trajectory.
  const std::vector<TrajectoryMsg> inbox = {restingMsg(2, 1, 0.0, Vec3(0, 10, 1)),
                                            restingMsg(1, 1, 0.0, Vec3(0, 5, 1))};
  (void)agent.step(0.0, inbox);
  for (int k = 1; k <= 300; ++k) {
    const double t = 0.01 * k;
    agent.onPeerState(1, t, Vec3(0, -5, 1), t);  // 10 m from where its trajectory rests
    (void)agent.step(t, {});
  }
  EXPECT_TRUE(agent.audit().flagged(1));
  EXPECT_TRUE(agent.audit().flagged(2));
  EXPECT_EQ(agent.stats().peers_flagged, 2);
  int on_timeline = 0;
  for (const AgentEvent& e : agent.stats().events) {
    on_timeline += e.kind == AgentEventKind::kPeerFlagged ? 1 : 0;
  }
  EXPECT_EQ(on_timeline, 2);
  agent.onTwoWriters(1, 3.1);  // already flagged: not counted again
  EXPECT_EQ(agent.stats().peers_flagged, 2);
}

}  // namespace
}  // namespace swarmplan::swarm
