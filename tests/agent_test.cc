// The Agent state machine with a scripted planner: publication protocol per mode, delay-check
// failure, and hostile messages that are rejected, counted and never disturb the drone.
#include "swarmplan/swarm/agent.h"

#include <gtest/gtest.h>

#include "agent_test_util.h"
#include "swarmplan/traj/trajectory_distance.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace swarmplan::swarm {
namespace {

using testing::StraightPlanner;

const auto options = testing::agentOptions;
const auto kFixed = testing::fixedCompute;

traj::TrajectoryMsg peerMsg(int id, std::uint64_t seq, double stamp, const Vec3& at,
                            traj::TrajectoryMsg::Kind kind = traj::TrajectoryMsg::Kind::kCommitted) {
  const traj::UniformBspline s(std::vector<Vec3>(4, at), stamp, 0.15);
  return traj::TrajectoryMsg::fromBspline(s, id, seq, kind, stamp, 0.2);
}

TEST(Agent, APeerHeldBeforeItsClockIsMeasuredWidensTheDelayCheckByTheLimit) {
  // Before its first pong a peer's clock may be off by anything up to agent.clock_offset_limit_ms
  // (assumed): its messages may arrive that much later than their stamps say, so the window
  // covers the limit (docs/design.md section 4, "Clocks that disagree"); once measured, the
  // bound. A peer never heard of widens nothing.
  StraightPlanner planner;
  swarm::AgentOptions o = options(DelayMode::kCdd);
  Agent agent = testing::cruisingAgent(&planner, o);
  const double base = o.delay_check.window_s;
  EXPECT_NEAR(agent.delayCheck().windowS(), base, 1e-12);
  const double now = 3.0;
  // Parked far off the line of travel: no conflict, no replan.
  const traj::UniformBspline parked(std::vector<Vec3>(40, Vec3(5, 6, 1)), now, 0.15);
  (void)agent.step(now, std::vector{traj::TrajectoryMsg::fromBspline(
                            parked, 1, 1, traj::TrajectoryMsg::Kind::kCommitted, now, 0.2)});
  double t = now;
  while (agent.phase() != swarm::AgentPhase::kIdle && agent.phase() != swarm::AgentPhase::kDone) {
    (void)agent.step(t += 0.01, {});
  }
  (void)agent.step(t += 0.01, {});
  EXPECT_NEAR(agent.clockResidualS(), o.clock.offset_limit_s, 1e-12);
  EXPECT_NEAR(agent.delayCheck().windowS(), base + o.clock.offset_limit_s, 1e-12);
  testing::measurePeer(&agent, t, 0.06);
  while (agent.phase() != swarm::AgentPhase::kIdle && agent.phase() != swarm::AgentPhase::kDone) {
    (void)agent.step(t += 0.01, {});
  }
  (void)agent.step(t += 0.01, {});
  EXPECT_NEAR(agent.clockResidualS(), 0.03, 1e-9);
  EXPECT_NEAR(agent.delayCheck().windowS(), base + 0.03, 1e-9);
}

TEST(Agent, AnAnnouncedHoverIsPublishedOnceBeforeTheFirstStep) {
  // A drone held at its start (the DDS agent until its peers' clocks are measured) publishes
  // its hover first, so that peers already flying plan around it; the first step does not
  // publish it again, and nothing more is announced.
  StraightPlanner planner;
  Agent agent(options(DelayMode::kCdd), Vec3(0, 0, 1), 0.0, &planner, kFixed);
  const auto first = agent.announce(0.0);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].kind, traj::TrajectoryMsg::Kind::kCommitted);
  EXPECT_LT((first[0].toBspline().position(5.0) - Vec3(0, 0, 1)).norm(), 1e-9);  // at its start
  EXPECT_TRUE(agent.announce(0.01).empty());
  for (const auto& m : agent.step(0.02, {})) {
    EXPECT_NE(m.kind, traj::TrajectoryMsg::Kind::kCommitted) << "the hover again";
  }
  // Without an announcement the first step publishes the hover.
  Agent plain(options(DelayMode::kCdd), Vec3(0, 0, 1), 0.0, &planner, kFixed);
  const auto out = plain.step(0.02, {});
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.front().kind, traj::TrajectoryMsg::Kind::kCommitted);
}

TEST(Agent, NoneModeCommitsInOneStep) {
  StraightPlanner planner(0.15);
  Agent agent(options(DelayMode::kNone), Vec3(0, 0, 1), 0.0, &planner, kFixed);
  std::vector<traj::TrajectoryMsg> all;
  for (int k = 0; k <= 20; ++k) {
    for (auto& m : agent.step(k * 0.01, {})) all.push_back(m);
  }
  ASSERT_FALSE(all.empty());
  for (const auto& m : all) EXPECT_EQ(m.kind, traj::TrajectoryMsg::Kind::kCommitted);
  EXPECT_GE(agent.stats().commits, 1);
}

TEST(Agent, DelayCheckPublishesNewThenCommitted) {
  StraightPlanner planner(0.15);
  Agent agent(options(DelayMode::kAll), Vec3(0, 0, 1), 0.0, &planner, kFixed);
  std::vector<traj::TrajectoryMsg> all;
  for (int k = 0; k <= 40; ++k) {
    for (auto& m : agent.step(k * 0.01, {})) all.push_back(m);
  }
  ASSERT_GE(all.size(), 3u);
  // The first step announces the hover at the start (peers know the drone before it plans).
  EXPECT_EQ(all[0].kind, traj::TrajectoryMsg::Kind::kCommitted);
  EXPECT_DOUBLE_EQ(all[0].stamp_s, 0.0);
  for (const Vec3& q : all[0].control_points) EXPECT_LT((q - Vec3(0, 0, 1)).norm(), 1e-12);
  EXPECT_EQ(all[1].kind, traj::TrajectoryMsg::Kind::kNew);
  EXPECT_EQ(all[2].kind, traj::TrajectoryMsg::Kind::kCommitted);
  EXPECT_NEAR(all[2].stamp_s - all[1].stamp_s, 0.15, 0.011);  // δ_DC later
  EXPECT_EQ(agent.stats().delay_check_failures, 0);
  // The committed trajectory is continuous at point A: it still starts where the drone was.
  EXPECT_LT((agent.committed().position(0.0) - Vec3(0, 0, 1)).norm(), 1e-9);
}

TEST(Agent, RequestedReplanRunsEvenAfterCommittingToTheGoal) {
  StraightPlanner planner(0.15);
  AgentOptions o = options(DelayMode::kNone);
  o.goal = Vec3(3, 0, 1);  // within the horizon: the first plan ends at the goal
  Agent agent(o, Vec3(0, 0, 1), 0.0, &planner, kFixed);
  for (int k = 0; k <= 100; ++k) (void)agent.step(k * 0.01, {});
  ASSERT_TRUE(agent.committedToGoal());
  EXPECT_EQ(agent.phase(), AgentPhase::kDone);
  const int calls = planner.calls;
  for (int k = 101; k <= 200; ++k) (void)agent.step(k * 0.01, {});
  EXPECT_EQ(planner.calls, calls);  // done: no more plans by itself
  agent.requestReplan(2.005);
  EXPECT_EQ(agent.stats().replan_requests, 1);
  (void)agent.step(2.01, {});
  EXPECT_EQ(planner.calls, calls + 1);
  for (int k = 202; k <= 300; ++k) (void)agent.step(k * 0.01, {});
  EXPECT_EQ(agent.phase(), AgentPhase::kDone);  // back to done once the new plan is committed
  EXPECT_EQ(planner.calls, calls + 1);
}

TEST(Agent, PublicationRuleFailsTheCheckWhenAPeerPublishesANewTrajectory) {
  AgentOptions o = options(DelayMode::kAll);
  o.delay_check.rule = DelayCheckRule::kPublication;
  // Delay-check failures of a drone that plans at t = 0 and receives `msg` at 0.05 s.
  const auto failuresWith = [&](const traj::TrajectoryMsg& msg) {
    StraightPlanner planner(0.15);
    Agent agent(o, Vec3(0, 0, 1), 0.0, &planner, kFixed);
    agent.step(0.0, {});  // plans
    agent.step(0.05, std::vector<traj::TrajectoryMsg>{msg});
    for (int k = 6; k <= 40; ++k) agent.step(k * 0.01, {});
    return agent.stats().delay_check_failures;
  };
  // The paper's rule: a new trajectory published inside the window fails it, however far.
  EXPECT_EQ(failuresWith(peerMsg(1, 1, 0.05, Vec3(0, 8, 1), traj::TrajectoryMsg::Kind::kNew)), 1);
  // A committed trajectory (the confirmation of a `new` one, Alg. 3 line 11, or a hover) fails
  // it only when it conflicts.
  EXPECT_EQ(failuresWith(peerMsg(1, 1, 0.05, Vec3(0, 8, 1))), 0);
  EXPECT_EQ(failuresWith(peerMsg(1, 1, 0.05, Vec3(2, 0, 1))), 1);
}

TEST(Agent, ConflictRuleFailsOnlyOnARealConflict) {
  StraightPlanner planner(0.15);
  Agent agent(options(DelayMode::kAll), Vec3(0, 0, 1), 0.0, &planner, kFixed);
  agent.step(0.0, {});
  // A far peer does not fail the check; a peer parked on the path does.
  agent.step(0.02, std::vector<traj::TrajectoryMsg>{peerMsg(1, 1, 0.02, Vec3(0, 8, 1))});
  agent.step(0.03, std::vector<traj::TrajectoryMsg>{peerMsg(2, 1, 0.03, Vec3(2, 0, 1))});
  for (int k = 4; k <= 40; ++k) agent.step(k * 0.01, {});
  EXPECT_EQ(agent.stats().delay_check_failures, 1);
}

/// Two drones crossing at the origin (A east along y = 0, B north along x = 0) plan at t = 0 and
/// publish their `new` trajectories together; every message arrives 100 ms after it was sent.
/// Returns the two agents at t = 0.2 s, when both delay checks (δ_DC 150 ms) have ended.
std::pair<Agent, Agent> crossTogether(const DelayCheckOptions& dc, StraightPlanner* pa,
                                      StraightPlanner* pb) {
  AgentOptions oa = options(dc.mode), ob = options(dc.mode);
  oa.delay_check = ob.delay_check = dc;
  oa.goal = Vec3(5, 0, 1);
  ob.id = 1;
  ob.goal = Vec3(0, 5, 1);
  Agent a(oa, Vec3(-5, 0, 1), 0.0, pa, kFixed), b(ob, Vec3(0, -5, 1), 0.0, pb, kFixed);
  std::vector<std::pair<double, traj::TrajectoryMsg>> to_a, to_b;  // (arrival time, message)
  const auto due = [](std::vector<std::pair<double, traj::TrajectoryMsg>>& q, double now) {
    std::vector<traj::TrajectoryMsg> out;
    for (auto it = q.begin(); it != q.end();) {
      if (it->first <= now + 1e-9) {
        out.push_back(it->second);
        it = q.erase(it);
      } else {
        ++it;
      }
    }
    return out;
  };
  for (int k = 0; k <= 20; ++k) {
    const double now = k * 0.01;
    for (auto& m : a.step(now, due(to_a, now))) to_b.emplace_back(now + 0.1, m);
    for (auto& m : b.step(now, due(to_b, now))) to_a.emplace_back(now + 0.1, m);
  }
  return {std::move(a), std::move(b)};
}

TEST(Agent, LiteralCddCommitsTwoCrossingPlansPublishedTogether) {
  // The hole in Alg. 2 with the literal t_max (design section 4, S1): the two new trajectories
  // cross, but their end points (2, 0) and (0, 2) are 2.8 m apart, beyond 2 x_max = 0.4 m, so
  // neither drone watches the other and both commit. The swept danger set and mode all watch the
  // crossing peer and fail both checks.
  const DelayCheckOptions literal{.mode = DelayMode::kCdd,
                                  .rule = DelayCheckRule::kPublication,
                                  .window_s = 0.15,
                                  .t_max_s = 0.1,
                                  .danger_set = DangerSet::kEndpoints};
  DelayCheckOptions swept = literal;
  swept.danger_set = DangerSet::kSwept;
  const DelayCheckOptions all{.mode = DelayMode::kAll,
                              .rule = DelayCheckRule::kConflict,
                              .window_s = 0.15,
                              .t_max_s = 0.1};
  StraightPlanner p1(0.15), p2(0.15);
  const auto [a, b] = crossTogether(literal, &p1, &p2);
  EXPECT_EQ(a.stats().delay_check_failures, 0);
  EXPECT_EQ(b.stats().delay_check_failures, 0);
  EXPECT_GE(a.stats().delay_check_tests, 1);  // B's `new` arrived inside A's window
  EXPECT_TRUE(traj::conflicts(a.committed(), b.committed(), 0.2, 0.5));
  for (const DelayCheckOptions& safe : {swept, all}) {
    StraightPlanner q1(0.15), q2(0.15);
    const auto [c, d] = crossTogether(safe, &q1, &q2);
    EXPECT_EQ(c.stats().delay_check_failures, 1) << toString(safe.mode);
    EXPECT_EQ(d.stats().delay_check_failures, 1) << toString(safe.mode);
    EXPECT_FALSE(traj::conflicts(c.committed(), d.committed(), 0.2, 0.5));
  }
}

TEST(Agent, HostileMessagesAreRejectedCountedAndHarmless) {
  StraightPlanner planner(0.15);
  Agent agent(options(DelayMode::kCdd), Vec3(0, 0, 1), 0.0, &planner, kFixed);
  for (int k = 0; k <= 50; ++k) agent.step(k * 0.01, {});
  const traj::UniformBspline before = agent.committed();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<traj::TrajectoryMsg> hostile;
  auto nan_msg = peerMsg(1, 1, 0.5, Vec3(1, 0, 1));
  nan_msg.control_points[2] = Vec3(nan, 0, 1);
  hostile.push_back(nan_msg);
  auto inf_msg = peerMsg(1, 2, 0.5, Vec3(1, 0, 1));
  inf_msg.radius_m = std::numeric_limits<double>::infinity();
  hostile.push_back(inf_msg);
  auto huge = peerMsg(1, 3, 0.5, Vec3(1, 0, 1));
  huge.control_points.assign(100000, Vec3(1, 0, 1));
  hostile.push_back(huge);
  auto degree = peerMsg(1, 4, 0.5, Vec3(1, 0, 1));
  degree.degree = 7;
  hostile.push_back(degree);
  hostile.push_back(peerMsg(0, 5, 0.5, Vec3(1, 0, 1)));     // own id
  hostile.push_back(peerMsg(-4, 6, 0.5, Vec3(1, 0, 1)));    // impossible id
  hostile.push_back(peerMsg(1, 7, 1000.0, Vec3(1, 0, 1)));  // stamp far in the future
  auto zero_dt = peerMsg(1, 8, 0.5, Vec3(1, 0, 1));
  zero_dt.dt_s = 0.0;
  hostile.push_back(zero_dt);
  hostile.push_back(peerMsg(3, 10, 0.5, Vec3(0, 9, 1)));  // valid
  hostile.push_back(peerMsg(3, 9, 0.5, Vec3(0, 9, 1)));   // stale (older sequence)
  agent.step(0.51, hostile);
  EXPECT_EQ(agent.peers().rejected(), 9);
  EXPECT_EQ(agent.peers().accepted(), 1);
  EXPECT_EQ(agent.peers().peerIds(), std::vector<int>{3});
  // The drone keeps flying the trajectory it had.
  for (double t = 0.5; t < 3.0; t += 0.1) {
    EXPECT_LT((agent.committed().position(t) - before.position(t)).norm(), 1e-9);
  }
  EXPECT_TRUE(agent.committed().controlPoints().allFinite());
}

TEST(Agent, FailingPlannerKeepsASafeStop) {
  class Failing final : public planner::TrajectoryPlanner {
   public:
    planner::PlanResult plan(const planner::PlanRequest&) override {
      planner::PlanResult r;
      r.status = planner::PlanStatus::kNoPath;
      r.reason = "scripted failure";
      return r;
    }
  } failing;
  Agent agent(options(DelayMode::kCdd), Vec3(0, 0, 1), 0.0, &failing, kFixed);
  for (int k = 0; k <= 100; ++k) agent.step(k * 0.01, {});
  EXPECT_GT(agent.stats().plan_failures, 0);
  EXPECT_NE(agent.stats().last_failure.find("scripted failure"), std::string::npos);
  // Counted by class: every failure here is a "no path".
  ASSERT_EQ(agent.stats().plan_failures_by_reason.size(), 1u);
  EXPECT_EQ(agent.stats().plan_failures_by_reason.at("no path"), agent.stats().plan_failures);
  EXPECT_LT(agent.committed().velocity(1.0).norm(), 1e-12);  // at rest where it started
  EXPECT_LT((agent.committed().position(1.0) - Vec3(0, 0, 1)).norm(), 1e-12);
}

/// An agent in cdd mode cruising east at 1 m/s by t = 3 s (StraightPlanner).
Agent cruisingAgent(StraightPlanner* planner) {
  return testing::cruisingAgent(planner, options(DelayMode::kCdd));
}

TEST(Agent, UnsafeFarAheadOnlyAsksForAReplan) {
  StraightPlanner planner(0.15);
  Agent agent = cruisingAgent(&planner);
  const traj::UniformBspline before = agent.committed();
  ASSERT_NEAR(before.velocity(3.0).norm(), 1.0, 0.02);
  const int requests = agent.stats().replan_requests;
  EXPECT_FALSE(agent.onTrajectoryUnsafe(3.0, 6.0));  // ~3 m ahead: the brake rests long before
  EXPECT_EQ(agent.stats().replan_requests, requests + 1);
  EXPECT_EQ(agent.stats().emergency_stops, 0);
  EXPECT_EQ(agent.committed().controlPoints(), before.controlPoints());
}

TEST(Agent, UnsafeSoonBrakesWithinTheDecelerationAndPublishes) {
  StraightPlanner planner(0.15);
  Agent agent = cruisingAgent(&planner);
  const traj::UniformBspline before = agent.committed();
  const double now = 3.0, decel = agent.options().brake_decel_mps2;
  ASSERT_NEAR(before.velocity(now).norm(), 1.0, 0.02);
  ASSERT_TRUE(agent.onTrajectoryUnsafe(now, now + 0.6));
  EXPECT_EQ(agent.stats().emergency_stops, 1);
  EXPECT_EQ(agent.phase(), AgentPhase::kIdle);  // any pending plan was dropped
  const traj::UniformBspline b = agent.committed();
  // Unchanged up to the next knot: no jump in the reference the controller tracks.
  const double dt = b.knotSpan();
  const double t_j = b.startTime() + std::ceil((now - b.startTime()) / dt + 1e-9) * dt;
  for (double t = now - 0.2; t <= t_j + 1e-9; t += 0.01) {
    EXPECT_LT((b.position(t) - before.position(t)).norm(), 1e-9) << t;
    EXPECT_LT((b.velocity(t) - before.velocity(t)).norm(), 1e-9) << t;
  }
  // Then the speed never grows, the deceleration stays within the brake's, and it ends at rest
  // on the line of travel, short of v^2 / (2 a) plus three knot spans at speed.
  const double v0 = before.velocity(now).norm();
  double last_speed = b.velocity(t_j).norm();
  for (double t = t_j; t <= b.endTime(); t += 0.01) {
    EXPECT_LE(b.velocity(t).norm(), last_speed + 1e-9) << t;
    last_speed = b.velocity(t).norm();
    EXPECT_LE(b.acceleration(t).norm(), decel + 1e-6) << t;
  }
  EXPECT_LT(b.velocity(b.endTime()).norm(), 1e-9);
  const Vec3 rest = b.position(b.endTime());
  EXPECT_LT(std::abs(rest.y()) + std::abs(rest.z() - 1.0), 1e-6);
  const double travelled = rest.x() - before.position(now).x();
  EXPECT_GT(travelled, 0.0);
  EXPECT_LT(travelled, v0 * v0 / (2 * decel) + 3 * dt * v0 + 1e-6);
  // At rest two knot spans (the fixed control points) plus v / a (rounded up to knots) after t_j.
  EXPECT_LE(b.endTime(), t_j + 2 * dt + std::ceil(v0 / decel / dt) * dt + 1e-9);
  // The next step publishes the brake (executed, with priority for its receivers).
  const auto out = agent.step(now + 0.01, {});
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.front().kind, traj::TrajectoryMsg::Kind::kBrake);
  EXPECT_TRUE(out.front().isCommitted());
  EXPECT_LT((out.front().toBspline().position(b.endTime()) - rest).norm(), 1e-9);
  // Braking again changes nothing: the committed trajectory already stops as fast.
  EXPECT_FALSE(agent.onTrajectoryUnsafe(now + 0.01, now + 0.6));
  EXPECT_EQ(agent.stats().emergency_stops, 1);
}

TEST(Agent, BrakeFollowsTheCurveItWasOn) {
  // One plan: three quarters of a circle of radius 2 m about the origin at 2 m/s, then failures
  // (the agent keeps that trajectory).
  class ArcPlanner final : public planner::TrajectoryPlanner {
   public:
    planner::PlanResult plan(const planner::PlanRequest& req) override {
      planner::PlanResult r;
      if (calls_++ > 0) {
        r.status = planner::PlanStatus::kNoPath;
        return r;
      }
      Path arc;
      for (int k = 0; k <= 60; ++k) {
        const double a = 1.5 * std::numbers::pi * k / 60;
        arc.push_back(Vec3(2 * std::cos(a), 2 * std::sin(a), 1));
      }
      traj::PathFitOptions fit;
      fit.nominal_speed_mps = 2.0;
      fit.nominal_acceleration_mps2 = 2.0;
      fit.knot_span_s = 0.15;
      r.trajectory = traj::pathToBspline(arc, req.start, req.start_time_s, fit);
      r.status = planner::PlanStatus::kSuccess;
      return r;
    }

   private:
    int calls_ = 0;
  } planner;
  AgentOptions o = options(DelayMode::kNone);
  o.goal = Vec3(0, -2, 1);
  o.brake_decel_mps2 = 2.0;  // a long stop: ~1 m along the curve
  Agent agent(o, Vec3(2, 0, 1), 0.0, &planner, kFixed);
  const double now = 2.5;
  for (int k = 0; k <= 250; ++k) (void)agent.step(k * 0.01, {});
  ASSERT_GT(agent.committed().velocity(now).norm(), 1.5);
  ASSERT_TRUE(agent.onTrajectoryUnsafe(now, now + 0.5));
  const traj::UniformBspline& b = agent.committed();
  const double travelled = (b.position(b.endTime()) - b.position(now)).norm();
  EXPECT_GT(travelled, 0.8);
  // It stays on the circle (a straight stop would leave it by a few tenths of a metre here).
  for (double t = now; t <= b.endTime(); t += 0.01) {
    const Vec3 p = b.position(t);
    EXPECT_LT(std::abs(std::hypot(p.x(), p.y()) - 2.0), 0.06) << t;
  }
  EXPECT_LT(b.velocity(b.endTime()).norm(), 1e-9);
}

TEST(Agent, OnlyPeersThatCanComeNearArePlannedAgainst) {
  StraightPlanner planner(0.15);
  // Without re-publication the store keeps every peer (no range rule, peer_store.h): the
  // planner's own reach decides whom it plans against.
  AgentOptions o = options(DelayMode::kNone);
  o.republish_period_s = 0.0;
  Agent agent(o, Vec3(0, 0, 1), 0.0, &planner, kFixed);
  // Hovering 3 m and 40 m away; a third 40 m away flies to 2 m from the drone's start.
  const traj::UniformBspline incoming(
      std::vector<Vec3>{Vec3(40, 0, 1), Vec3(40, 0, 1), Vec3(40, 0, 1), Vec3(30, 0, 1),
                        Vec3(20, 0, 1), Vec3(10, 0, 1), Vec3(2, 0, 1), Vec3(2, 0, 1),
                        Vec3(2, 0, 1)},
      0.0, 1.0);
  const std::vector<traj::TrajectoryMsg> inbox{
      peerMsg(1, 1, 0.0, Vec3(0, 3, 1)), peerMsg(2, 1, 0.0, Vec3(0, 40, 1)),
      traj::TrajectoryMsg::fromBspline(incoming, 3, 1, traj::TrajectoryMsg::Kind::kCommitted, 0.0,
                                       0.2)};
  (void)agent.step(0.0, inbox);
  ASSERT_EQ(planner.calls, 1);
  EXPECT_EQ(agent.peers().peerIds().size(), 3u);
  EXPECT_EQ(planner.last_peers, 2u);  // the one hovering 40 m away is left out
  EXPECT_EQ(agent.stats().planned_peer_trajectories, 2);
}

}  // namespace
}  // namespace swarmplan::swarm
