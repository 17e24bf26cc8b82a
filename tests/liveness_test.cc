// The liveness mechanisms (docs/design.md, "Liveness"): the relaxed J_w thresholds, the give-way
// rule, the guide's local goals, and a parked agent that steps aside for a waiting peer and
// returns.
#include <gtest/gtest.h>

#include <cmath>

#include "cli_test_util.h"
#include "straight_planner.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/planner/planner.h"
#include "swarmplan/setup/drone_options.h"
#include "swarmplan/setup/world_maps.h"
#include "swarmplan/map/obstacles.h"
#include "swarmplan/map/occupancy_grid.h"
#include "swarmplan/map/raycast.h"
#include "swarmplan/optim/cost_terms.h"
#include "swarmplan/planner/guide_path.h"
#include "swarmplan/swarm/agent.h"
#include "swarmplan/swarm/give_way.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan {
namespace {

using traj::PeerTrajectory;
using traj::UniformBspline;

UniformBspline restingAt(const Vec3& p, double t0 = 0.0) {
  return UniformBspline(std::vector<Vec3>(4, p), t0, 0.15);
}

TEST(SwarmRelax, ClearanceRule) {
  optim::CostOptions o;  // C = 0.2 + 0.2 + 0.6 = 1.0, hard = 0.5, touching = 0.4, eps = 0.05
  constexpr double kFar = 1e9;
  EXPECT_DOUBLE_EQ(optim::relaxedSwarmClearance(o, 0.2, kFar, kFar), 1.0);
  // Closer than C at the start: not closer than it is.
  EXPECT_DOUBLE_EQ(optim::relaxedSwarmClearance(o, 0.2, 0.7, kFar), 0.65);
  // Resting 0.8 m from the goal: the goal may be reached, never below the hard separation.
  EXPECT_DOUBLE_EQ(optim::relaxedSwarmClearance(o, 0.2, kFar, 0.8), 0.75);
  EXPECT_DOUBLE_EQ(optim::relaxedSwarmClearance(o, 0.2, kFar, 0.3), 0.5);
  // Never below touching, whatever the start.
  EXPECT_DOUBLE_EQ(optim::relaxedSwarmClearance(o, 0.2, 0.3, kFar), 0.4);
}

TEST(SwarmRelax, OnlyRestingPeersRelaxAtTheGoal) {
  optim::CostOptions o;
  const UniformBspline own(
      std::vector<Vec3>{
          {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {3, 0, 1}, {3, 0, 1}, {3, 0, 1}},
      0.0, 0.5);
  const Vec3 goal(3, 0, 1);
  std::vector<PeerTrajectory> peers;
  peers.push_back({restingAt(Vec3(3, 0.8, 1)), 0.2, 1});  // parked 0.8 m beside the goal
  // Moving past the goal, ending 0.8 m beside it: not resting, keeps C.
  peers.push_back(
      {UniformBspline(
           std::vector<Vec3>{
               {3, 5, 1}, {3, 4, 1}, {3, 3, 1}, {3, 2, 1}, {3, 0.8, 1}, {3, 0.8, 1}, {3, 0.8, 1}},
           0.0, 0.5),
       0.2, 2});
  const optim::SwarmAnchors anchors{own.position(0.0), goal};
  const optim::SwarmSamples relaxed = optim::prepareSwarmSamples(own, peers, o, &anchors);
  EXPECT_DOUBLE_EQ(relaxed.clearance_m[0], 0.75);
  EXPECT_DOUBLE_EQ(relaxed.clearance_m[1], 1.0);
  o.swarm_relax = false;  // the paper's constant C
  const optim::SwarmSamples plain = optim::prepareSwarmSamples(own, peers, o, &anchors);
  EXPECT_DOUBLE_EQ(plain.clearance_m[0], 1.0);
}

/// J_w's metric (eq. 7) with c = 4: the vertical axis counts half.
double ellipsoidal(const Vec3& a, const Vec3& b) {
  Vec3 d = a - b;
  d.z() *= 0.5;
  return d.norm();
}

/// One replan in RMADER's circle world (no obstacles) from (-6, 0, 1) towards a goal, with one
/// peer resting at `rest` from t = 0 on.
planner::PlanResult planBesideRestingPeer(const Vec3& goal, const Vec3& rest, bool yield) {
  const config::Scenario s =
      config::loadScenario(testing::sourcePath("configs/scenarios/circle10.yaml"));
  static const setup::WorldMaps maps = setup::buildMaps(s);
  planner::PlannerOptions o = setup::plannerOptions(s);
  if (!yield) o.pipeline.remove(planner::AimRule::kYieldRestPoints);
  planner::Planner planner(o, maps.inflated.get(), maps.esdf.get());
  planner.setCheckField(maps.exact.get());
  planner::PlanRequest req;
  req.start.pos_m = Vec3(-6, 0, 1);
  req.start_time_s = 1.0;
  req.goal = goal;
  req.local_goal = goal;
  req.horizon_m = 7.0;
  req.peers.push_back({restingAt(rest), 0.2, 1});
  return planner.plan(req);
}

TEST(YieldRestPoints, AReplanDoesNotPlanToStopWhereAPeerStops) {
  // The goal is 12 m away, so the guide aims 7 m ahead, at (1, 0, 1): where the peer rests.
  const Vec3 rest(1, 0, 1);
  const planner::PlanResult r = planBesideRestingPeer(Vec3(6, 0, 1), rest, true);
  ASSERT_TRUE(r.ok()) << r.reason;
  const Vec3 end = r.trajectory.position(r.trajectory.endTime());
  // The aim moved to the nearest point at least C = 1 m (ellipsoidal) from the rest point; the
  // trajectory ends near it (the terminal cost is soft) and makes progress.
  EXPECT_GE(ellipsoidal(end, rest), 0.9);
  EXPECT_GE(end.x(), -1.0);
  // Without it the replan aims at the peer; whatever J_w makes of that, it ends nearer to it.
  const planner::PlanResult off = planBesideRestingPeer(Vec3(6, 0, 1), rest, false);
  if (off.ok()) {
    EXPECT_LT(ellipsoidal(off.trajectory.position(off.trajectory.endTime()), rest),
              ellipsoidal(end, rest));
  }
}

TEST(YieldRestPoints, TheFinalGoalIsNeverMoved) {
  // The goal is 5 m away, so the aim is the goal itself; the peer rests 0.8 m beside it (goals
  // close together): the replan still ends at the goal (G1; J_w's goal relaxation lets it).
  const Vec3 goal(-1, 0, 1);
  const planner::PlanResult r = planBesideRestingPeer(goal, goal + Vec3(0, 0.8, 0), true);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_LT((r.trajectory.position(r.trajectory.endTime()) - goal).norm(), 0.3);
}

swarm::PeerIntent waitingPeer(int id, const Vec3& at, const Vec3& goal) {
  return {id, at, at, goal};
}

TEST(GiveWay, ParkedDroneStepsAsideForAWaitingPeerItBlocks) {
  swarm::GiveWayOptions o;
  // Parked at (0, 0.2); a waiting peer at (-2, 0) wants to go to (3, 0) through it.
  const swarm::GiveWayQuery me{5, Vec3(0, 0.2, 1), Vec3(0, 0.2, 1), 0.3};
  const std::vector<swarm::PeerIntent> peers{waitingPeer(7, Vec3(-2, 0, 1), Vec3(3, 0, 1))};
  const auto gw = swarm::giveWay(me, peers, o);
  ASSERT_TRUE(gw.has_value());
  EXPECT_EQ(gw->peer_id, 7);
  // aside_m off the peer's way, on the side the drone is on (+y).
  EXPECT_NEAR(gw->aim.y(), o.aside_m, 1e-9);
  EXPECT_NEAR(gw->aim.x(), 0.0, 1e-9);
  o.enabled = false;
  EXPECT_FALSE(swarm::giveWay(me, peers, o).has_value());
}

TEST(GiveWay, PriorityWaitingAndDistance) {
  const swarm::GiveWayOptions o;
  // Drone 5 on its way (not parked) blocks drone 7's way: 7 has no priority over 5.
  const swarm::GiveWayQuery me{5, Vec3(0, 0, 1), Vec3(10, 10, 1), 0.3};
  const std::vector<swarm::PeerIntent> lower{waitingPeer(7, Vec3(-2, 0, 1), Vec3(3, 0, 1))};
  EXPECT_FALSE(swarm::giveWay(me, lower, o).has_value());
  // Drone 2 has priority over 5: 5 gives way.
  const std::vector<swarm::PeerIntent> higher{waitingPeer(2, Vec3(-2, 0, 1), Vec3(3, 0, 1))};
  EXPECT_TRUE(swarm::giveWay(me, higher, o).has_value());
  // A peer on the move is not waiting.
  swarm::PeerIntent moving = higher[0];
  moving.rest_point = Vec3(3, 0, 1);
  EXPECT_FALSE(swarm::giveWay(me, std::vector{moving}, o).has_value());
  // A peer at its goal is not waiting either.
  const std::vector<swarm::PeerIntent> home{waitingPeer(2, Vec3(0.5, 0, 1), Vec3(0.5, 0, 1))};
  EXPECT_FALSE(swarm::giveWay(me, home, o).has_value());
  // Too far to matter, or off its way.
  const std::vector<swarm::PeerIntent> far{waitingPeer(2, Vec3(-5, 0, 1), Vec3(3, 0, 1))};
  EXPECT_FALSE(swarm::giveWay(me, far, o).has_value());
  const std::vector<swarm::PeerIntent> off{waitingPeer(2, Vec3(-2, 2, 1), Vec3(3, 2, 1))};
  EXPECT_FALSE(swarm::giveWay(me, off, o).has_value());
}

TEST(GiveWay, ADroneStillOnItsWayDoesNotGiveWay) {
  const swarm::GiveWayOptions o;
  // Drone 5 blocks waiting drone 2's way, and 2 has priority; 5 gives way only once its own
  // trajectory rests where it is (it stopped), not while it is still flying on.
  swarm::GiveWayQuery me{5, Vec3(0, 0, 1), Vec3(10, 10, 1), 0.3};
  const std::vector<swarm::PeerIntent> higher{waitingPeer(2, Vec3(-2, 0, 1), Vec3(3, 0, 1))};
  me.rest_point = Vec3(2, 2, 1);  // on its way
  EXPECT_FALSE(swarm::giveWay(me, higher, o).has_value());
  me.rest_point = Vec3(0.1, 0, 1);  // stopped
  EXPECT_TRUE(swarm::giveWay(me, higher, o).has_value());
  // Parked at its goal, it gives way whatever its trajectory.
  swarm::GiveWayQuery parked{5, Vec3(0, 0.2, 1), Vec3(0, 0.2, 1), 0.3, Vec3(2, 2, 1)};
  EXPECT_TRUE(swarm::giveWay(parked, higher, o).has_value());
}

TEST(GiveWay, ADroneOnThePeersGoalStepsOffIt) {
  const swarm::GiveWayOptions o;
  const swarm::GiveWayQuery me{5, Vec3(3, 0.1, 1), Vec3(3, 0.1, 1), 0.3};  // parked on it
  const std::vector<swarm::PeerIntent> peers{waitingPeer(7, Vec3(1.5, 0, 1), Vec3(3, 0, 1))};
  const auto gw = swarm::giveWay(me, peers, o);
  ASSERT_TRUE(gw.has_value());
  EXPECT_GE((gw->aim - Vec3(3, 0, 1)).norm(), o.aside_m - 1e-9);
}

/// A 16 x 8 m room split by a wall at x = 0 with one gap at |y| < 0.6, inflated by 0.25 m.
map::OccupancyGrid wallWithGap() {
  map::WorldMap w;
  w.bounds = {Vec3(-8, -4, 0), Vec3(8, 4, 2)};
  w.resolution_m = 0.1;
  w.obstacles.push_back(map::Box{Vec3(-0.1, -4, 0), Vec3(0.1, -0.6, 2)});
  w.obstacles.push_back(map::Box{Vec3(-0.1, 0.6, 0), Vec3(0.1, 4, 2)});
  return map::rasterize(w, 0.25);
}

TEST(GuidePath, LocalGoalsLeadThroughTheGap) {
  const map::OccupancyGrid grid = wallWithGap();
  planner::GuidePath guide;
  const Vec3 goal(4, -3, 1);
  Vec3 at(-4, -3, 1);
  // The straight-line local goal 7 m ahead lies behind the wall: the start does not see it.
  const Vec3 straight = at + (goal - at).normalized() * 7.0;
  EXPECT_FALSE(map::lineOfSight(grid, at, straight));
  // Along the guide every local goal is in sight, and walking from one to the next crosses the
  // wall through its gap.
  for (int step = 0; step < 10 && (at - goal).norm() > 0.1; ++step) {
    const auto aim = guide.localGoal(at, goal, 7.0, grid);
    ASSERT_TRUE(aim.has_value());
    EXPECT_TRUE(map::lineOfSight(grid, at, *aim)) << "step " << step;
    EXPECT_LE((*aim - at).norm(), 7.0 + 1e-9);
    at = *aim;
  }
  EXPECT_LT((at - goal).norm(), 0.1);
  EXPECT_EQ(guide.builds(), 1);  // one route, reused
  // Far off the route (the drone gave way): planned again.
  (void)guide.localGoal(Vec3(-4, 3, 1), goal, 7.0, grid);
  EXPECT_EQ(guide.builds(), 2);
}

/// Drone 0 at its goal (0, 0, 1), no delay check, a 10 ms compute charge; peer 1 flies to
/// (4, 0, 1).
swarm::AgentOptions parkedOptions() {
  swarm::AgentOptions o;
  o.id = 0;
  o.goal = Vec3(0, 0, 1);
  o.knot_span_s = 0.15;
  o.delay_check.mode = swarm::DelayMode::kNone;
  o.peer_goals[1] = Vec3(4, 0, 1);
  return o;
}

TEST(GiveWay, ParkedAgentStepsAsideAndReturns) {
  testing::StraightPlanner planner;
  const swarm::AgentOptions o = parkedOptions();
  swarm::Agent agent(o, o.goal, 0.0, &planner, [](const planner::PlanResult&) { return 0.01; });
  double t = 0.0;
  auto run = [&](double until, const std::vector<traj::TrajectoryMsg>& inbox) {
    bool first = true;
    for (; t <= until + 1e-9; t += 0.01) {
      (void)agent.step(t, first ? std::span<const traj::TrajectoryMsg>(inbox)
                                : std::span<const traj::TrajectoryMsg>());
      first = false;
    }
  };
  run(1.0, {});
  ASSERT_EQ(agent.phase(), swarm::AgentPhase::kDone);  // parked at its goal
  // Peer 1 waits at (-2, 0) on its way to (4, 0), straight through the parked drone.
  const auto msg = traj::TrajectoryMsg::fromBspline(restingAt(Vec3(-2, 0, 1), t), 1, 1,
                                                    traj::TrajectoryMsg::Kind::kCommitted, t, 0.2);
  run(1.5, {msg});
  EXPECT_EQ(agent.stats().give_ways, 1);
  ASSERT_FALSE(planner.goals.empty());
  EXPECT_GE((planner.goals.back() - o.goal).norm(), o.give_way.aside_m - 1e-6);
  // The peer has passed (it rests at its goal now): after hold_s the drone flies back and parks.
  const auto home = traj::TrajectoryMsg::fromBspline(restingAt(Vec3(4, 0, 1), t), 1, 2,
                                                     traj::TrajectoryMsg::Kind::kCommitted, t, 0.2);
  run(8.0, {home});
  EXPECT_LT((planner.goals.back() - o.goal).norm(), 1e-9);
  EXPECT_TRUE(agent.committedToGoal());
  EXPECT_EQ(agent.stats().give_ways, 1);
}

TEST(GiveWay, AFlaggedPeerIsNotGivenWay) {
  // The scene above, with peer 1 flagged first (two participants claimed its id, peer_audit.h):
  // its waiting stop is still avoided, but the parked drone does not leave its goal for it.
  testing::StraightPlanner planner;
  const swarm::AgentOptions o = parkedOptions();
  swarm::Agent agent(o, o.goal, 0.0, &planner, [](const planner::PlanResult&) { return 0.01; });
  double t = 0.0;
  for (; t <= 1.0 + 1e-9; t += 0.01) (void)agent.step(t, {});
  ASSERT_EQ(agent.phase(), swarm::AgentPhase::kDone);
  agent.onTwoWriters(1, t);
  ASSERT_TRUE(agent.audit().flagged(1));
  const std::vector<traj::TrajectoryMsg> inbox = {traj::TrajectoryMsg::fromBspline(
      restingAt(Vec3(-2, 0, 1), t), 1, 1, traj::TrajectoryMsg::Kind::kCommitted, t, 0.2)};
  (void)agent.step(t, inbox);
  for (t += 0.01; t <= 4.0; t += 0.01) (void)agent.step(t, {});
  EXPECT_EQ(agent.stats().give_ways, 0);
  EXPECT_TRUE(agent.committedToGoal());
  EXPECT_EQ(agent.peers().peerIds(), std::vector<int>{1});  // still held: an obstacle
}

}  // namespace
}  // namespace swarmplan
