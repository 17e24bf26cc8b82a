// The pipeline's aim rules and candidate sources as free functions (planner/planner_stages.h),
// each on its own constructed scene: what it returns, and when it returns nothing.
#include <gtest/gtest.h>

#include "planner_test_util.h"

#include <cmath>

#include "frontend_test_util.h"
#include "swarmplan/frontend/path_utils.h"
#include "swarmplan/map/raycast.h"
#include "swarmplan/planner/planner_stages.h"

namespace swarmplan::planner {
namespace {

using frontend::testing::box;
using frontend::testing::TestWorld;

using testing::movingPeer;

traj::UniformBspline ownLine(const Vec3& from, const Vec3& to, double speed) {
  traj::PathFitOptions fit;
  fit.nominal_speed_mps = speed;
  fit.knot_span_s = 0.15;
  traj::KinematicState s;
  s.pos_m = from;
  return traj::pathToBspline({from, to}, s, 0.0, fit);
}

/// J_w's ellipsoidal distance (eq. 7, E = diag(1, 1, 1/c)).
double ellipsoidal(const Vec3& a, const Vec3& b, double c) {
  Vec3 d = a - b;
  d.z() /= std::sqrt(c);
  return d.norm();
}

struct OpenRoom {
  TestWorld w{{Vec3(-2, -4, 0), Vec3(12, 4, 2)}, 0.1, {}};
  PlannerOptions o;
  StageContext ctx{o, w.inflated, w.field};
};

TEST(AimRules, YieldMovesAnAimOffAPeersRestPointButNeverTheFinalGoal) {
  OpenRoom r;
  PlanRequest req;
  req.start.pos_m = Vec3(0, 0, 1);
  req.goal = Vec3(10, 0, 1);
  const Vec3 aim(6, 0, 1);
  req.peers.push_back(movingPeer(Vec3(6, 2, 1), aim, 1.0));  // rests on the aim
  const Vec3 moved = yieldRestPoints(r.ctx, req, aim);
  const double c = r.o.optimizer.cost.swarmClearance(0.2);
  EXPECT_GT((moved - aim).norm(), 0.1);
  EXPECT_GE(ellipsoidal(moved, aim, r.o.optimizer.cost.ellipsoid_c), c - 1e-9);
  EXPECT_FALSE(r.w.inflated.occupiedAt(moved));
  // The final goal stays (G1: never aim away from the goal); no peers: the aim stays.
  EXPECT_EQ(yieldRestPoints(r.ctx, req, *req.goal), *req.goal);
  req.peers.clear();
  EXPECT_EQ(yieldRestPoints(r.ctx, req, aim), aim);
}

TEST(AimRules, PinGoalOnlyForAPlanToTheFinalGoalFromNearIt) {
  PlannerOptions o;
  PlanRequest req;
  req.goal = Vec3(10, 0, 1);
  req.local_goal = *req.goal;
  req.start.pos_m = Vec3(9, 0, 1);  // 1 m < pin_goal_within_m
  EXPECT_TRUE(pinsGoal(o, req));
  req.start.pos_m = Vec3(5, 0, 1);  // too far
  EXPECT_FALSE(pinsGoal(o, req));
  req.start.pos_m = Vec3(9, 0, 1);
  req.local_goal = Vec3(9.5, 0, 1);  // a local goal short of the goal
  EXPECT_FALSE(pinsGoal(o, req));
  req.local_goal = *req.goal;
  o.pipeline.remove(AimRule::kPinGoal);
  EXPECT_FALSE(pinsGoal(o, req));
}

TEST(CandidateSources, CommittedWayIsExtendedToTheLocalGoalAndDroppedWhenBlocked) {
  OpenRoom r;
  PlanRequest req;
  req.start.pos_m = Vec3(0.02, 0, 1);
  req.committed_way = {Vec3(0, 0, 1), Vec3(2, 1, 1), Vec3(4, 1, 1)};
  const std::optional<Path> way = committedWay(r.ctx, req, Vec3(8, 0, 1));
  ASSERT_TRUE(way);
  EXPECT_EQ(way->front(), req.start.pos_m);
  EXPECT_EQ(way->back(), Vec3(8, 0, 1));
  EXPECT_EQ(way->size(), 4u);
  // A stop is not a way.
  req.committed_way = {Vec3(0, 0, 1), Vec3(0.05, 0, 1)};
  EXPECT_FALSE(committedWay(r.ctx, req, Vec3(8, 0, 1)));
  // A way through an obstacle seen since it was planned is dropped.
  const TestWorld walled({Vec3(-2, -4, 0), Vec3(12, 4, 2)}, 0.1,
                         {box(Vec3(1.8, 0.5, 0), Vec3(2.2, 1.5, 2))});
  const StageContext wctx{r.o, walled.inflated, walled.field};
  req.committed_way = {Vec3(0, 0, 1), Vec3(2, 1, 1), Vec3(4, 1, 1)};
  EXPECT_FALSE(committedWay(wctx, req, Vec3(8, 0, 1)));
}

/// Head-on: the own line 0 -> 8 m at 2 m/s against a peer flying 8 -> 0 m in 4 s.
struct HeadOn : OpenRoom {
  PlanRequest req;
  traj::UniformBspline own = ownLine(Vec3(0, 0, 1), Vec3(8, 0, 1), 2.0);
  HeadOn() {
    req.start.pos_m = Vec3(0, 0, 1);
    req.local_goal = Vec3(8, 0, 1);
    req.goal = req.local_goal;
    req.peers.push_back(movingPeer(Vec3(8, 0, 1), Vec3(0, 0, 1), 4.0));
  }
};

TEST(CandidateSources, PeerDetoursPassTheConflictOnEitherSide) {
  HeadOn h;
  const std::optional<PeerConflict> conflict = earliestPeerConflict(h.ctx, h.own, h.req);
  ASSERT_TRUE(conflict);
  // Within C at the conflict, farther before it.
  const double c = h.o.optimizer.cost.swarmClearance(0.2);
  const auto gap = [&](double t) {
    return ellipsoidal(h.own.position(t), h.req.peers[0].traj.position(t),
                       h.o.optimizer.cost.ellipsoid_c);
  };
  EXPECT_LT(gap(conflict->t_s), c);
  EXPECT_GT(gap(conflict->t_s - 0.05), c - 0.15);
  for (double t = 0.0; t < conflict->t_s - 0.05; t += 0.05) EXPECT_GE(gap(t), c) << t;
  const std::vector<Path> detours = peerDetours(h.ctx, h.own, *conflict, h.req);
  ASSERT_EQ(detours.size(), 2u);
  const Vec3 p = h.req.peers[0].traj.position(conflict->t_s);
  const double d = h.o.optimizer.cost.swarmClearance(0.2) + h.o.detour_extra_m;
  for (const Path& path : detours) {
    ASSERT_EQ(path.size(), 3u);
    EXPECT_NEAR((path[1] - p).norm(), d, 1e-9);
    EXPECT_EQ(path.back(), h.req.local_goal);
  }
  EXPECT_LT(detours[0][1].y() * detours[1][1].y(), 0.0);  // one on each side
  // No peer, no conflict.
  h.req.peers.clear();
  EXPECT_FALSE(earliestPeerConflict(h.ctx, h.own, h.req));
}

TEST(CandidateSources, AWaitingPathStopsShortOfAParkedPeerAndKeepsItsClearance) {
  HeadOn h;
  h.req.peers = {movingPeer(Vec3(6, 1, 1), Vec3(5, 0, 1), 1.0)};  // parks on the way at x = 5
  const std::optional<PeerConflict> conflict = earliestPeerConflict(h.ctx, h.own, h.req);
  ASSERT_TRUE(conflict);
  const std::optional<Path> wait = waitingPath(h.ctx, h.own, conflict->t_s, h.req);
  ASSERT_TRUE(wait);
  const double c = h.o.optimizer.cost.swarmClearance(0.2);
  EXPECT_GE(ellipsoidal(wait->back(), Vec3(5, 0, 1), h.o.optimizer.cost.ellipsoid_c), c - 1e-9);
  EXPECT_GT(wait->back().x(), h.o.waiting_min_ahead_m);
  // Already resting as near the goal: a waiting plan gains nothing.
  h.req.committed_rest = wait->back();
  EXPECT_FALSE(waitingPath(h.ctx, h.own, conflict->t_s, h.req));
}

}  // namespace
}  // namespace swarmplan::planner
