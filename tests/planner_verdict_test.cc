// Typed candidate verdicts (plan_types.h): the PlanStatus derived from them, the per-class
// counts, and the verdicts Planner::plan gives in small scenes (CHECK against a peer, Algorithm 1).
#include <gtest/gtest.h>

#include "planner_test_util.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "frontend_test_util.h"
#include "swarmplan/planner/planner.h"
#include "swarmplan/traj/trajectory_distance.h"

namespace swarmplan::planner {
namespace {

using V = CandidateVerdict;
using S = SolveStep;

constexpr V kAll[] = {V::kFeasible,      V::kPrunedByPeers, V::kSkippedEnoughFeasible,
                      V::kSkippedBudget, V::kPathTooShort,  V::kOptimizerFailed,
                      V::kLimits,        V::kObstacle,      V::kPeer};
static_assert(std::size(kAll) == kVerdictCount);

TEST(PlanVerdict, EveryVerdictHasItsOwnName) {
  std::set<std::string> names;
  for (const V v : kAll) {
    const std::string name = toString(v);
    EXPECT_NE(name, "unknown");
    names.insert(name);
  }
  EXPECT_EQ(names.size(), kVerdictCount);
}

TEST(PlanVerdict, OnlyOptimizedVerdictsCountAsOptimized) {
  const std::set<V> optimized = {V::kFeasible, V::kOptimizerFailed, V::kLimits, V::kObstacle,
                                 V::kPeer};
  for (const V v : kAll) {
    CandidateOutcome c;
    c.verdict = v;
    EXPECT_EQ(c.optimized(), optimized.count(v) == 1) << toString(v);
    EXPECT_EQ(c.feasible(), v == V::kFeasible) << toString(v);
    EXPECT_EQ(c.prunedByPeers(), v == V::kPrunedByPeers) << toString(v);
  }
}

TEST(PlanVerdict, StatusOfEachClassAlone) {
  for (const V v : kAll) {
    const std::vector<V> one = {v};
    const PlanStatus expected = v == V::kFeasible   ? PlanStatus::kSuccess
                                : v == V::kPeer     ? PlanStatus::kCollidesWithPeer
                                : v == V::kObstacle ? PlanStatus::kCollidesWithObstacle
                                                    : PlanStatus::kOptimizationFailed;
    EXPECT_EQ(planStatus(one), expected) << toString(v);
    // Without a chosen candidate a feasible verdict does not count.
    EXPECT_EQ(failureStatus(one), v == V::kFeasible ? PlanStatus::kOptimizationFailed : expected)
        << toString(v);
  }
  EXPECT_EQ(planStatus({}), PlanStatus::kOptimizationFailed);
  EXPECT_EQ(failureStatus({}), PlanStatus::kOptimizationFailed);
}

TEST(PlanVerdict, PeerBeatsObstacleBeatsTheRestAndFeasibleBeatsAll) {
  const std::vector<V> rest = {V::kPrunedByPeers, V::kSkippedEnoughFeasible, V::kSkippedBudget,
                               V::kPathTooShort,  V::kOptimizerFailed,       V::kLimits};
  EXPECT_EQ(failureStatus(rest), PlanStatus::kOptimizationFailed);
  std::vector<V> with_obstacle = rest;
  with_obstacle.insert(with_obstacle.begin() + 2, V::kObstacle);
  EXPECT_EQ(failureStatus(with_obstacle), PlanStatus::kCollidesWithObstacle);
  std::vector<V> with_peer = with_obstacle;
  with_peer.push_back(V::kPeer);
  EXPECT_EQ(failureStatus(with_peer), PlanStatus::kCollidesWithPeer);
  EXPECT_EQ(planStatus(with_peer), PlanStatus::kCollidesWithPeer);
  with_peer.push_back(V::kFeasible);
  EXPECT_EQ(planStatus(with_peer), PlanStatus::kSuccess);
  EXPECT_EQ(failureStatus(with_peer), PlanStatus::kCollidesWithPeer);
}

TEST(PlanVerdict, CountsByClass) {
  PlanResult r;
  for (const V v : {V::kPeer, V::kFeasible, V::kPeer, V::kSkippedBudget, V::kPeer, V::kLimits}) {
    r.candidates.emplace_back();
    r.candidates.back().verdict = v;
  }
  const auto counts = verdictCounts(r);
  EXPECT_EQ(counts[static_cast<std::size_t>(V::kPeer)], 3);
  EXPECT_EQ(counts[static_cast<std::size_t>(V::kFeasible)], 1);
  EXPECT_EQ(counts[static_cast<std::size_t>(V::kSkippedBudget)], 1);
  EXPECT_EQ(counts[static_cast<std::size_t>(V::kLimits)], 1);
  EXPECT_EQ(counts[static_cast<std::size_t>(V::kObstacle)], 0);
  int total = 0;
  for (const int n : counts) total += n;
  EXPECT_EQ(total, 6);
  EXPECT_EQ(verdictCounts(PlanResult{}), (std::array<int, kVerdictCount>{}));
  EXPECT_EQ(verdicts(r).size(), 6u);
  EXPECT_EQ(verdicts(r)[3], V::kSkippedBudget);
}

// ---- Verdicts of Planner::plan in small scenes. ----

using frontend::testing::TestWorld;

using testing::movingPeer;

PlannerOptions sceneOptions() {
  PlannerOptions o;
  o.optimizer.cost.v_max_mps = 2.0;
  o.optimizer.cost.a_max_mps2 = 3.0;
  o.nominal_accel_fraction = 0.4;  // the initial timing's 1.2 m/s^2
  return o;
}

PlanRequest straightRequest(const Vec3& start, const Vec3& goal) {
  PlanRequest req;
  req.start.pos_m = start;
  req.local_goal = goal;
  req.seed = 3;
  return req;
}

TEST(PlanVerdict, CheckAgainstAPeerGivesPeerVerdictAndCollidesWithPeer) {
  // Open space; a peer flies head-on along the same line. With J_w off the optimizer keeps the
  // line, so the CHECK (not the optimizer) has to catch the peer.
  const TestWorld w({Vec3(-2, -4, 0), Vec3(10, 4, 2)}, 0.2, {});
  PlannerOptions o = sceneOptions();
  o.optimizer.cost.lambda_swarm = 0.0;
  o.pipeline.remove(CandidateSource::kPeerDetours);  // would find the way round (PeerDetour)
  o.pipeline.remove(CandidateSource::kWaiting);      // would stop short of the peer (WaitingPlan)
  Planner planner(o, &w.inflated, &w.field);
  PlanRequest req = straightRequest(Vec3(0, 0, 1), Vec3(6, 0, 1));
  req.peers.push_back(movingPeer(Vec3(6, 0, 1), Vec3(0, 0, 1), 4.0));
  const PlanResult r = planner.plan(req);
  EXPECT_EQ(r.status, PlanStatus::kCollidesWithPeer) << r.reason;
  EXPECT_LT(r.chosen, 0);
  ASSERT_FALSE(r.candidates.empty());
  const auto counts = verdictCounts(r);
  EXPECT_GE(counts[static_cast<std::size_t>(V::kPeer)], 1);
  EXPECT_EQ(counts[static_cast<std::size_t>(V::kFeasible)], 0);
  for (const CandidateOutcome& c : r.candidates) {
    if (c.verdict == V::kPeer) {
      EXPECT_TRUE(c.optimized());
      EXPECT_NE(c.note.find("CHECK: peer"), std::string::npos) << c.note;
    }
  }
  EXPECT_EQ(r.status, failureStatus(verdicts(r)));

  // The same scene with the peer out of the way: feasible, success.
  req.peers = {movingPeer(Vec3(6, 3, 1), Vec3(0, 3, 1), 4.0)};
  const PlanResult ok = planner.plan(req);
  ASSERT_TRUE(ok.ok()) << ok.reason;
  EXPECT_EQ(ok.candidates[static_cast<std::size_t>(ok.chosen)].verdict, V::kFeasible);
  EXPECT_EQ(planStatus(verdicts(ok)), PlanStatus::kSuccess);
}

TEST(PeerDetour, AHeadOnPeerIsPassedBeside) {
  // The scene above: the only topological path is the line the peer flies head-on along, and
  // with J_w off its optimization keeps the line. peer_detours adds paths beside the peer's
  // position at the first conflict; one of them passes the CHECK.
  const TestWorld w({Vec3(-2, -4, 0), Vec3(10, 4, 2)}, 0.2, {});
  PlannerOptions o = sceneOptions();
  o.optimizer.cost.lambda_swarm = 0.0;
  Planner planner(o, &w.inflated, &w.field);
  PlanRequest req = straightRequest(Vec3(0, 0, 1), Vec3(6, 0, 1));
  req.peers.push_back(movingPeer(Vec3(6, 0, 1), Vec3(0, 0, 1), 4.0));
  const PlanResult r = planner.plan(req);
  ASSERT_TRUE(r.ok()) << r.reason;
  ASSERT_GE(r.candidates.size(), 2u);
  EXPECT_EQ(r.candidates.front().verdict, V::kPeer);  // the line
  const CandidateOutcome& chosen = r.candidates[static_cast<std::size_t>(r.chosen)];
  EXPECT_GT(r.chosen, 0);
  ASSERT_EQ(chosen.path.size(), 3u);  // start, beside the peer, local goal
  EXPECT_GT(std::abs(chosen.path[1].y()), 1.0);
  const double sep = 2 * o.radius_m + o.safety_margin_m;
  EXPECT_GE(traj::minDistance(r.trajectory, req.peers[0].traj, req.start_time_s,
                              std::max(r.trajectory.endTime(), req.peers[0].traj.endTime())),
            sep);
}

/// A corridor 1.2 m wide along x (walls at |y| >= 0.6) and 1.2 m high (floor below z = 0.4,
/// ceiling above z = 1.6): no way round or over a peer in it. A peer flies from x = 6 towards
/// the drone and parks at x = 3, on the drone's way to x = 7.
struct CorridorWithParkingPeer {
  TestWorld w{{Vec3(-2, -2, 0), Vec3(10, 2, 2)},
              0.1,
              {frontend::testing::box(Vec3(-2, 0.6, 0), Vec3(10, 2, 2)),
               frontend::testing::box(Vec3(-2, -2, 0), Vec3(10, -0.6, 2)),
               frontend::testing::box(Vec3(-2, -0.6, 0), Vec3(10, 0.6, 0.4)),
               frontend::testing::box(Vec3(-2, -0.6, 1.6), Vec3(10, 0.6, 2))}};
  PlanRequest req = straightRequest(Vec3(0, 0, 1), Vec3(7, 0, 1));
  CorridorWithParkingPeer() { req.peers.push_back(movingPeer(Vec3(6, 0, 1), Vec3(3, 0, 1), 2.0)); }
};

TEST(WaitingPlan, StopsShortOfAPeerParkedOnTheWay) {
  const CorridorWithParkingPeer scene;
  const PlanRequest& req = scene.req;
  PlannerOptions o = sceneOptions();
  PlannerOptions with = o;
  o.pipeline.remove(CandidateSource::kWaiting);
  Planner without(o, &scene.w.inflated, &scene.w.field);
  const PlanResult failed = without.plan(req);
  ASSERT_FALSE(failed.ok()) << "the scene must have no way past the peer";
  for (const CandidateOutcome& c : failed.candidates) EXPECT_FALSE(c.waiting);

  Planner planner(with, &scene.w.inflated, &scene.w.field);
  const PlanResult r = planner.plan(req);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_TRUE(r.waiting);
  const CandidateOutcome& chosen = r.candidates[static_cast<std::size_t>(r.chosen)];
  EXPECT_TRUE(chosen.waiting);
  EXPECT_EQ(chosen.verdict, V::kFeasible);
  EXPECT_NE(chosen.note.find("waiting plan"), std::string::npos) << chosen.note;
  // It moves towards the goal, comes to rest, and keeps J_w's C (1.0 m) from the parked peer.
  const Vec3 end = r.trajectory.position(r.trajectory.endTime());
  EXPECT_GT(end.x(), 1.5);  // as close as C allows (the peer rests at x = 3)
  EXPECT_LT(r.trajectory.velocity(r.trajectory.endTime()).norm(), 1e-6);
  const Vec3 rest = req.peers[0].traj.position(req.peers[0].traj.endTime());
  EXPECT_GE((end - rest).norm(), 0.95);
  const double sep = 2 * o.radius_m + o.safety_margin_m;
  EXPECT_GE(traj::minDistance(r.trajectory, req.peers[0].traj, req.start_time_s,
                              std::max(r.trajectory.endTime(), req.peers[0].traj.endTime())),
            sep);
}

TEST(WaitingPlan, OnlyWhenItStopsNearerTheGoalThanTheCommittedTrajectory) {
  // The waiting plan stops at x ~ 2 (the peer parks at x = 3, C = 1 m).
  CorridorWithParkingPeer scene;
  Planner planner(sceneOptions(), &scene.w.inflated, &scene.w.field);
  scene.req.committed_rest = Vec3(0.5, 0, 1);  // the committed stop is short of it: wait at x ~ 2
  const PlanResult wait = planner.plan(scene.req);
  ASSERT_TRUE(wait.ok()) << wait.reason;
  EXPECT_TRUE(wait.waiting);
  scene.req.committed_rest = Vec3(1.9, 0, 1);  // already rests about as far: nothing to gain
  const PlanResult hold = planner.plan(scene.req);
  EXPECT_FALSE(hold.ok());
  for (const CandidateOutcome& c : hold.candidates) EXPECT_FALSE(c.waiting);
}

TEST(WaitingPlan, NoneWhenTheReplanSucceedsOrNoPeerConflicts) {
  // The peer parks beside the corridor's end, out of the way: an ordinary plan, not a waiting one.
  CorridorWithParkingPeer scene;
  scene.req.peers = {movingPeer(Vec3(9, 0, 1), Vec3(9.5, 0, 1), 1.0)};
  Planner planner(sceneOptions(), &scene.w.inflated, &scene.w.field);
  const PlanResult r = planner.plan(scene.req);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_FALSE(r.waiting);
  for (const CandidateOutcome& c : r.candidates) EXPECT_FALSE(c.waiting);
}

// Unobserved space ahead: a field in which everything beyond x = 1.5 is never observed (a known
// field, Planner::setKnownField). A drone flying at 2 m/s towards the goal at x = 7 cannot keep
// its first known_window_s (0.67 s, ~1.3 m) r + margin from it, so no candidate passes the
// CHECK; the waiting source stops it short of the first unobserved sample instead, at rest in
// observed space, and without the source the replan fails.
struct UnobservedBeyond final : map::DistanceField {
  double x0;
  explicit UnobservedBeyond(double x) : x0(x) {}
  double distance(const Vec3& p) const override { return x0 - p.x(); }
  double distanceAndGradient(const Vec3& p, Vec3* grad) const override {
    *grad = Vec3(-1, 0, 0);
    return distance(p);
  }
};

TEST(WaitingPlan, StopsShortOfUnobservedSpaceAhead) {
  const TestWorld w({Vec3(-2, -3, 0), Vec3(10, 3, 2)}, 0.1, {});
  const UnobservedBeyond unobserved(1.5);
  PlanRequest req = straightRequest(Vec3(0, 0, 1), Vec3(7, 0, 1));
  req.start.vel_mps = Vec3(2.0, 0, 0);
  PlannerOptions o = sceneOptions();
  o.known_window_s = 0.67;
  PlannerOptions with = o;
  o.pipeline.remove(CandidateSource::kWaiting);
  Planner without(o, &w.inflated, &w.field);
  without.setKnownField(&unobserved);
  const PlanResult failed = without.plan(req);
  ASSERT_FALSE(failed.ok()) << "the window must reach unobserved space";
  EXPECT_NE(failed.reason.find("observed-space"), std::string::npos) << failed.reason;

  Planner planner(with, &w.inflated, &w.field);
  planner.setKnownField(&unobserved);
  const PlanResult r = planner.plan(req);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_TRUE(r.waiting);
  // At rest, and on the way (sampled 5x finer than the CHECK) never within r + margin of the
  // unobserved space, less the chord between the CHECK's samples.
  EXPECT_LT(r.trajectory.velocity(r.trajectory.endTime()).norm(), 1e-6);
  for (double t = r.trajectory.startTime(); t <= r.trajectory.endTime(); t += 0.01) {
    ASSERT_GE(unobserved.distance(r.trajectory.position(t)), with.knownClearanceM() - 0.005) << t;
  }
  EXPECT_GT(r.trajectory.position(r.trajectory.endTime()).x(), 0.6);  // a stop from 2 m/s: 0.67 m
}

TEST(LimitsRetry, AResultTheCheckRejectsIsRetimedSlower) {
  // Open space, 10 m straight. The initial spline cruises 4 % above v_max and J_d is so weak
  // that the optimizer keeps it there: within its own 5 % (usable), above the CHECK's 3 %.
  const TestWorld w({Vec3(-2, -4, 0), Vec3(14, 4, 2)}, 0.2, {});
  PlannerOptions o = sceneOptions();
  o.nominal_speed_fraction = 1.04;
  o.optimizer.cost.lambda_feasibility = 1e-4;
  o.optimizer.polish_max_evaluations = 0;
  o.optimizer.smoothness_preconditioner_mu = 0.0;  // it finds its way back within the 3 % here
  const PlanRequest req = straightRequest(Vec3(0, 0, 1), Vec3(10, 0, 1));
  PlannerOptions with = o;
  for (S& step : o.pipeline.solve) {
    if (step == S::kSlower) step = S::kSlowerIfInfeasible;
  }
  Planner without(o, &w.inflated, &w.field);
  const PlanResult failed = without.plan(req);
  ASSERT_FALSE(failed.ok()) << "the scene must give a result the CHECK's limits reject";
  EXPECT_EQ(failed.candidates.front().verdict, V::kLimits) << failed.candidates.front().note;
  Planner planner(with, &w.inflated, &w.field);
  const PlanResult r = planner.plan(req);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_LE(optim::checkLimits(r.trajectory, 2.0, 3.0, 0.03, 0.01).max_velocity_mps, 2.06);
}

TEST(PlanVerdict, AlgorithmOnePrunesTheSideAPeerBlocks) {
  // One box between start and goal: a path on either side. A peer parked beside the box on the
  // left (y > 0) blocks that side at the nominal speed; the right side stays.
  const TestWorld w({Vec3(-5, -5, 0), Vec3(5, 5, 2)}, 0.1,
                    {frontend::testing::box(Vec3(-0.5, -1, 0), Vec3(0.5, 1, 2))});
  PlannerOptions o = sceneOptions();
  o.stop_after_feasible = 0;  // optimize every survivor, so none is skipped
  Planner planner(o, &w.inflated, &w.field);
  PlanRequest req = straightRequest(Vec3(-3, 0, 1), Vec3(3, 0, 1));
  req.peers.push_back(movingPeer(Vec3(0, 1.6, 1), Vec3(0, 1.7, 1), 30.0));
  const PlanResult r = planner.plan(req);
  ASSERT_GE(r.candidates.size(), 2u) << r.reason;
  const auto counts = verdictCounts(r);
  EXPECT_GE(counts[static_cast<std::size_t>(V::kPrunedByPeers)], 1) << r.reason;
  for (const CandidateOutcome& c : r.candidates) {
    if (!c.prunedByPeers()) continue;
    EXPECT_FALSE(c.optimized());
    EXPECT_NE(c.note.find("Algorithm 1"), std::string::npos);
    double max_y = -1e9;
    for (const Vec3& p : c.path) max_y = std::max(max_y, p.y());
    EXPECT_GT(max_y, 0.5);  // the left detour
  }
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_FALSE(r.candidates[static_cast<std::size_t>(r.chosen)].prunedByPeers());
}

// ---- The final goal pinned (pin_goal) and the map bounds in the CHECK. ----

/// Open space; the drone flies its last 1.8 m to its final goal; a peer hovers 1.0 m above it,
/// drifting 2 cm (not at rest for the whole plan, so J_w keeps its full C there: 1.0 m against
/// an ellipsoidal distance of 0.5 m). The CHECK (0.5 m, Euclidean) allows the goal.
struct PeerAboveTheGoal {
  TestWorld w{{Vec3(-2, -3, 0), Vec3(8, 3, 3)}, 0.2, {}};
  PlanRequest req = straightRequest(Vec3(2.2, 0, 1), Vec3(4, 0, 1));
  PeerAboveTheGoal() {
    req.goal = Vec3(4, 0, 1);
    req.peers.push_back(movingPeer(Vec3(4.02, 0, 2), Vec3(4, 0, 2), 1.0));
  }
};

TEST(PinnedGoal, APeerNearTheGoalDoesNotHoldTheEndShortOfIt) {
  const PeerAboveTheGoal scene;
  PlannerOptions o = sceneOptions();
  o.pipeline.remove(AimRule::kGuide);
  PlannerOptions with = o;
  o.pipeline.remove(AimRule::kPinGoal);
  Planner free_end(o, &scene.w.inflated, &scene.w.field);
  const PlanResult held = free_end.plan(scene.req);
  ASSERT_TRUE(held.ok()) << held.reason;
  const Vec3 end_free = held.trajectory.position(held.trajectory.endTime());
  EXPECT_GT((end_free - *scene.req.goal).norm(), 0.1) << "J_w does not hold the end: vacuous";
  Planner pinned_end(with, &scene.w.inflated, &scene.w.field);
  const PlanResult r = pinned_end.plan(scene.req);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_LT((r.trajectory.position(r.trajectory.endTime()) - *scene.req.goal).norm(), 1e-9);
  EXPECT_LT(r.trajectory.velocity(r.trajectory.endTime()).norm(), 1e-9);
}

TEST(MapBounds, TheCheckRejectsATrajectoryLeavingTheMapAndAStartOutsideComesBack) {
  // A low room (z <= 1.3): with J_b off, a drone dodging a head-on peer flying 0.25 m below its
  // line climbs out of it, and the CHECK must say so.
  const TestWorld w({Vec3(-2, -3, 0), Vec3(10, 3, 1.3)}, 0.1, {});
  PlannerOptions o = sceneOptions();
  o.optimizer.cost.lambda_bounds = 0.0;
  o.pipeline.remove(CandidateSource::kPeerDetours).remove(CandidateSource::kWaiting);
  PlanRequest req = straightRequest(Vec3(0, 0, 1), Vec3(8, 0, 1));
  req.peers.push_back(movingPeer(Vec3(8, 0, 0.75), Vec3(0, 0, 0.75), 4.0));
  Planner planner(o, &w.inflated, &w.field);
  const PlanResult r = planner.plan(req);
  bool left = false;
  for (const CandidateOutcome& c : r.candidates) {
    left = left || c.note.find("leaves the map") != std::string::npos;
  }
  EXPECT_TRUE(left) << r.reason;
  if (r.ok()) {
    for (double t = r.trajectory.startTime(); t <= r.trajectory.endTime(); t += 0.01) {
      EXPECT_LE(r.trajectory.position(t).z(), 1.3 + 1e-6) << "t " << t;
    }
  }
  // A start 5 cm above the ceiling (tracking error at the bound): the front end searches from
  // inside, and the plan goes no higher and comes back in.
  Planner open(sceneOptions(), &w.inflated, &w.field);
  const PlanRequest out = straightRequest(Vec3(0, 0, 1.35), Vec3(6, 0, 1));
  const PlanResult back = open.plan(out);
  ASSERT_TRUE(back.ok()) << back.reason;
  for (double t = back.trajectory.startTime(); t <= back.trajectory.endTime(); t += 0.01) {
    EXPECT_LE(back.trajectory.position(t).z(), 1.35 + 1e-6) << "t " << t;
  }
  EXPECT_LE(back.trajectory.position(back.trajectory.endTime()).z(), 1.3);
}

TEST(TrackingBound, TwoDronesABrakeLeftInsideTheirPlannedRadiiCanPart) {
  // PX4 drones plan with radius r + b (body 0.2 m, tracking bound b = 0.6 m): 1.6 m apart at the
  // least. A tracking brake left two of them resting 1.4 m apart, bodies 1.0 m clear. A plan
  // straight away from the peer must pass the CHECK: the relaxed peer rule asks it to come no
  // closer than it starts, down to the bodies' touching. With that floor at the planned radii'
  // touching (1.6 m, b not known), no plan from there can pass and the two wait for ever (a
  // PX4 launch3 flight: 900 failed replans each, 110 s).
  const TestWorld w({Vec3(-4, -4, -2), Vec3(10, 4, 4)}, 0.2, {});
  PlannerOptions o = sceneOptions();
  o.radius_m = 0.8;
  traj::PeerTrajectory peer;
  peer.traj = traj::UniformBspline(std::vector<Vec3>(8, Vec3(0, 1.4, 1)), 0.0, 0.15);
  peer.radius_m = 0.8;
  peer.agent_id = 1;
  PlanRequest req = straightRequest(Vec3(0, 0, 1), Vec3(0, -3, 1));
  req.peers.push_back(peer);
  o.tracking_bound_m = 0.6;
  const PlanResult parts = Planner(o, &w.inflated, &w.field).plan(req);
  ASSERT_TRUE(parts.ok()) << parts.reason;
  const auto closest = [&](const traj::UniformBspline& plan) {
    double d = 1e9;
    for (double t = plan.startTime(); t <= plan.endTime(); t += 0.01) {
      d = std::min(d, (plan.position(t) - Vec3(0, 1.4, 1)).norm());
    }
    return d;
  };
  EXPECT_GE(closest(parts.trajectory), 1.4 - 0.01 - 1e-6);
  // Aimed past the peer, whatever it flies comes no closer than the start: the floor is the
  // start's distance, not the bodies' touching.
  PlanRequest past = straightRequest(Vec3(0, 0, 1), Vec3(0, 3, 1));
  past.peers.push_back(peer);
  const PlanResult r = Planner(o, &w.inflated, &w.field).plan(past);
  if (r.ok()) EXPECT_GE(closest(r.trajectory), 1.4 - 0.01 - 1e-6);
  // Without the bound the planned radii are bodies: 1.4 m is inside them, no plan passes.
  o.tracking_bound_m = 0.0;
  const PlanResult stuck = Planner(o, &w.inflated, &w.field).plan(req);
  EXPECT_FALSE(stuck.ok());
  EXPECT_EQ(stuck.status, PlanStatus::kCollidesWithPeer) << stuck.reason;
}

}  // namespace
}  // namespace swarmplan::planner
