// The emergency brake's free functions (swarm/brake.h) on a drone cruising east at 1 m/s: the
// stop along the committed trajectory, the choice for clearance, and the two decisions to brake.
#include "swarmplan/swarm/brake.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "swarmplan/traj/trajectory_distance.h"

namespace swarmplan::swarm {
namespace {

using traj::TrajectoryMsg;
using traj::UniformBspline;

/// East along y = 0, z = 1 at 1 m/s through x = 0 at t = 0, to rest at x = 6.
UniformBspline cruise() {
  std::vector<Vec3> q;
  for (int i = -2; i <= 40; ++i) q.emplace_back(0.15 * i, 0.0, 1.0);
  for (int k = 0; k < 2; ++k) q.push_back(q.back());
  return UniformBspline(q, -0.15, 0.15);
}

UniformBspline parkedAt(const Vec3& p, double t0) {
  return UniformBspline(std::vector<Vec3>(4, p), t0, 0.15);
}

/// A peer flying north along x = x_line, crossing y = 0 at t_cross, at 2 m/s.
UniformBspline crossing(double x_line, double t_cross) {
  std::vector<Vec3> q;
  for (int i = -1; i <= 55; ++i) q.emplace_back(x_line, -4.0 + 2.0 * 0.15 * i, 1.0);
  return UniformBspline(q, t_cross - 2.0, 0.15);
}

PeerStore storeWith(const UniformBspline& peer, TimeS now,
                    TrajectoryMsg::Kind kind = TrajectoryMsg::Kind::kCommitted) {
  PeerStoreOptions po;
  po.range.enabled = false;
  PeerStore store(0, po);
  const auto rejected = store.insert(TrajectoryMsg::fromBspline(peer, 1, 1, kind, now, 0.2), now);
  EXPECT_FALSE(rejected.has_value()) << *rejected;
  return store;
}

PeerStore noPeers() { return PeerStore(0, PeerStoreOptions{}); }

double restX(const UniformBspline& b) { return b.position(b.endTime()).x(); }

TEST(BrakeFree, TheStopKeepsTheCommittedTrajectoryToTheNextKnotAndRestsOnItsPath) {
  const UniformBspline c = cruise();
  const double now = 2.0;
  const UniformBspline b = brakeTrajectory(c, now, 4.0);
  EXPECT_DOUBLE_EQ(b.knotSpan(), c.knotSpan());
  EXPECT_DOUBLE_EQ(b.startTime(), c.startTime());
  for (double t = now; t <= 2.1; t += 0.01) {  // the first knot after now is t = 2.1
    EXPECT_LT((b.position(t) - c.position(t)).norm(), 1e-12) << t;
  }
  EXPECT_LT(b.velocity(b.endTime()).norm(), 1e-12);
  EXPECT_GT(restX(b), 2.1);
  EXPECT_LT(restX(b), 2.6);  // 1 m/s stopped at 4 m/s² within the fixed knots plus a little
  EXPECT_NEAR(b.position(b.endTime()).y(), 0.0, 1e-12);
  EXPECT_LT(b.restTime(), c.restTime());
  // Later starts and a gentler deceleration rest further along the same line.
  const UniformBspline later = brakeTrajectory(c, now, 4.0, 3);
  EXPECT_NEAR(restX(later) - restX(b), 3 * 0.15, 1e-9);
  const UniformBspline gentle = brakeTrajectory(c, now, 2.0);
  EXPECT_GT(restX(gentle), restX(b) + 0.05);
}

TEST(BrakeFree, WithoutPeersTheChoiceIsThePlainStop) {
  const UniformBspline c = cruise();
  const PeerStore store = noPeers();
  const BrakeOptions o;
  const BrakeChoice choice = chooseBrake(c, store, 2.0, c.restTime(), o);
  EXPECT_EQ(choice.clearance_m, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(choice.trajectory.controlPoints().isApprox(
      brakeTrajectory(c, 2.0, o.decel_mps2).controlPoints(), 0.0));
}

TEST(BrakeFree, TheChoiceRunsPastAPeerCrossingWhereThePlainStopRestsIfTheWayAllows) {
  const UniformBspline c = cruise();
  const double now = 2.0;
  const BrakeOptions o;
  const UniformBspline plain = brakeTrajectory(c, now, o.decel_mps2);
  const PeerStore store = storeWith(crossing(restX(plain) - 0.1, now + 2.0), now);
  const double plain_d = peerClearance(plain, store, now, o.separation_m);
  ASSERT_LT(plain_d, 0.2);
  // The committed trajectory known safe to its end: a later stop is clearer.
  const BrakeChoice far = chooseBrake(c, store, now, c.restTime(), o);
  EXPECT_GT(far.clearance_m, plain_d + 0.1);
  EXPECT_GT(restX(far.trajectory), restX(plain));
  EXPECT_NEAR(far.clearance_m, peerClearance(far.trajectory, store, now, o.separation_m), 1e-12);
  // Known safe only until now: no stop but the plain one fits.
  const BrakeChoice near = chooseBrake(c, store, now, now, o);
  EXPECT_DOUBLE_EQ(near.clearance_m, plain_d);
  EXPECT_DOUBLE_EQ(restX(near.trajectory), restX(plain));
}

TEST(BrakeFree, OwnSensingBrakesOnlyWhenAReplanHasNoTime) {
  const UniformBspline c = cruise();
  const PeerStore store = noPeers();
  const BrakeOptions o;
  const double now = 2.0;
  const double rest_s = brakeTrajectory(c, now, o.decel_mps2).restTime();
  EXPECT_FALSE(brakeForUnsafe(c, store, now, rest_s + o.reaction_s + 0.05, o).has_value());
  const auto brake = brakeForUnsafe(c, store, now, rest_s + o.reaction_s - 0.05, o);
  ASSERT_TRUE(brake.has_value());
  EXPECT_LT(brake->trajectory.restTime(), c.restTime());
  // Already at rest: nothing stops sooner.
  const UniformBspline hover = parkedAt(Vec3(0, 0, 1), 0.0);
  EXPECT_FALSE(brakeForUnsafe(hover, store, now, now + 0.01, o).has_value());
}

TEST(BrakeFree, ThePeerWatchFindsTheFirstCollisionWithAnExecutedTrajectoryOnly) {
  const UniformBspline c = cruise();
  const BrakeOptions o;
  const double now = 1.0;
  const UniformBspline parked = parkedAt(Vec3(4.0, 0.0, 1.0), now);
  const auto t_hit = firstPeerCollision(c, storeWith(parked, now), now, o);
  ASSERT_TRUE(t_hit.has_value());
  // Within the radii sum plus the margin (0.45 m) of x = 4 at 1 m/s: at about t = 3.55.
  EXPECT_NEAR(*t_hit, 4.0 - (0.2 + 0.2 + o.margin_m), 0.05);
  const auto t_new =
      firstPeerCollision(c, storeWith(parked, now, TrajectoryMsg::Kind::kNew), now, o);
  EXPECT_FALSE(t_new.has_value());  // a `new` one may never be flown
  const UniformBspline aside = parkedAt(Vec3(4.0, 2.0, 1.0), now);
  EXPECT_FALSE(firstPeerCollision(c, storeWith(aside, now), now, o).has_value());
  EXPECT_FALSE(firstPeerCollision(c, noPeers(), now, o).has_value());
}

TEST(BrakeFree, EachPeersCollideDistanceAndClearanceAreWidenedByItsWidening) {
  // A peer parked 0.6 m beside the line of travel: clear of the radii sum plus the margin
  // (0.45 m), not of it plus a clock widening of 0.5 m (v_max 2 m/s x 250 ms), which may put the
  // peer that much closer than its stamps say.
  const UniformBspline c = cruise();
  const BrakeOptions o;
  const double now = 1.0;
  const PeerStore store = storeWith(parkedAt(Vec3(4.0, 0.6, 1.0), now), now);
  EXPECT_FALSE(firstPeerCollision(c, store, now, o).has_value());
  EXPECT_FALSE(firstPeerCollision(c, store, now, o, [](int) { return 0.1; }).has_value());
  const PeerWidening widen = [](int id) { return id == 1 ? 0.5 : 0.0; };
  const auto t_hit = firstPeerCollision(c, store, now, o, widen);
  ASSERT_TRUE(t_hit.has_value());
  // Within sqrt(0.95^2 - 0.6^2) = 0.737 m of x = 4 along the line, at 1 m/s.
  EXPECT_NEAR(*t_hit, 4.0 - std::sqrt(0.95 * 0.95 - 0.36), 0.05);
  // Only the peer's own widening counts.
  EXPECT_FALSE(firstPeerCollision(c, store, now, o, [](int id) { return id == 1 ? 0.0 : 0.5; })
                   .has_value());
  // The clearance is the distance less the widening: 0.6 - 0.5.
  EXPECT_NEAR(peerClearance(c, store, now, o.separation_m), 0.6, 0.01);
  EXPECT_NEAR(peerClearance(c, store, now, o.separation_m, widen), 0.1, 0.01);
  // Late enough, the widened collision calls for the peer brake; unwidened nothing does.
  const double late = *t_hit - 0.2;
  const auto brake = brakeForPeer(c, store, late, *t_hit, late + 0.2, o, widen);
  ASSERT_TRUE(brake.has_value());
  EXPECT_GT(brake->clearance_m, peerClearance(c, store, late, o.separation_m, widen) + 0.1);
}

TEST(BrakeFree, ThePeerBrakeWaitsUntilNeitherAReplanNorTheStopCanWait) {
  const UniformBspline c = cruise();
  const BrakeOptions o;
  const UniformBspline parked = parkedAt(Vec3(3.0, 0.0, 1.0), 0.0);
  // Early: the collision (about t = 2.55) is far beyond the stop and a replan's point A.
  {
    const double now = 0.5;
    const PeerStore store = storeWith(parked, now);
    const auto t_hit = firstPeerCollision(c, store, now, o);
    ASSERT_TRUE(t_hit.has_value());
    EXPECT_FALSE(brakeForPeer(c, store, now, *t_hit, now + 0.2, o).has_value());
  }
  // Late: the stop (at rest past t_hit - reaction) cannot wait, and it is clearer than flying on.
  const double now = 2.0;
  const PeerStore store = storeWith(parked, now);
  const auto t_hit = firstPeerCollision(c, store, now, o);
  ASSERT_TRUE(t_hit.has_value());
  const auto brake = brakeForPeer(c, store, now, *t_hit, now + 0.2, o);
  ASSERT_TRUE(brake.has_value());
  EXPECT_LT(restX(brake->trajectory), 3.0 - 0.4);
  EXPECT_GT(brake->clearance_m, peerClearance(c, store, now, o.separation_m) + 0.1);
}

}  // namespace
}  // namespace swarmplan::swarm
