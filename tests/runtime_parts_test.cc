// The clock-free pieces of the distributed runtime: resampling received states onto the
// states.csv grid, peer liveness from state streams, the vehicle in the loop, and the PeerStore
// behaviour the fault tolerance relies on (a dead peer's committed trajectory stays).
#include <gtest/gtest.h>

#include "swarmplan/runtime/peer_liveness.h"
#include "swarmplan/runtime/state_resampler.h"
#include "swarmplan/runtime/tracked_vehicle.h"
#include "swarmplan/swarm/peer_store.h"

namespace swarmplan::runtime {
namespace {

TEST(StateResampler, InterpolatesHoldsStartBeforeAndRestsAfter) {
  StateResampler r({Vec3(0, 0, 1), Vec3(5, 5, 1)});
  ASSERT_TRUE(r.add(0, 0.10, Vec3(1, 0, 1), Vec3(1, 0, 0)));
  ASSERT_TRUE(r.add(0, 0.20, Vec3(2, 0, 1), Vec3(3, 0, 0)));
  EXPECT_FALSE(r.add(0, 0.20, Vec3(9, 9, 9), Vec3::Zero()));  // duplicate stamp
  EXPECT_FALSE(r.add(0, 0.15, Vec3(9, 9, 9), Vec3::Zero()));  // out of order
  EXPECT_FALSE(r.add(7, 0.3, Vec3::Zero(), Vec3::Zero()));    // unknown drone
  EXPECT_FALSE(r.add(1, std::nan(""), Vec3::Zero(), Vec3::Zero()));
  ASSERT_TRUE(r.add(1, 0.12, Vec3(5, 4, 1), Vec3(0, -1, 0)));

  const auto g = r.resample(0.0, r.lastStampS(0.0), 100.0);
  ASSERT_EQ(g.size(), 21u);  // 0.00 .. 0.20
  EXPECT_DOUBLE_EQ(g[5].t_s, 0.05);
  EXPECT_TRUE(g[5].positions[0].isApprox(Vec3(0, 0, 1)));  // before the first sample: start
  EXPECT_TRUE(g[5].velocities[0].isZero());
  EXPECT_NEAR(g[15].positions[0].x(), 1.5, 1e-9);  // halfway between 0.10 and 0.20
  EXPECT_NEAR(g[15].velocities[0].x(), 2.0, 1e-9);
  EXPECT_TRUE(g[20].positions[0].isApprox(Vec3(2, 0, 1)));
  // Drone 1 stopped publishing at 0.12: at rest where it was last seen.
  EXPECT_TRUE(g[20].positions[1].isApprox(Vec3(5, 4, 1)));
  EXPECT_TRUE(g[20].velocities[1].isZero());
  EXPECT_TRUE(r.resample(1.0, 0.5, 100.0).empty());
}

TEST(StateResampler, DeadDroneFollowsItsLastCommittedTrajectory) {
  StateResampler r({Vec3(0, 0, 1)});
  ASSERT_TRUE(r.add(0, 0.0, Vec3(0, 0, 1), Vec3::Zero()));
  std::vector<Vec3> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(0.1 * i, 0.0, 1.0);
  const traj::UniformBspline committed(pts, 0.0, 0.1);
  r.setContinuation(0, committed);
  const auto g = r.resample(0.0, 1.0, 10.0);
  ASSERT_EQ(g.size(), 11u);
  EXPECT_TRUE(g[0].positions[0].isApprox(Vec3(0, 0, 1)));  // the sample itself
  EXPECT_TRUE(g[3].positions[0].isApprox(committed.position(0.3)));
  EXPECT_TRUE(g[3].velocities[0].isApprox(committed.velocity(0.3)));
  EXPECT_TRUE(g[10].positions[0].isApprox(committed.position(committed.endTime())));
}

TEST(PeerLiveness, SilentPeerIsLostOnceDonePeerIsNot) {
  PeerLiveness l(1.0);
  l.onState(1, 0.0, false);
  l.onState(2, 0.0, true);
  EXPECT_TRUE(l.update(0.9).empty());
  const auto lost = l.update(1.5);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0], 1);
  EXPECT_TRUE(l.update(3.0).empty());  // reported once
  EXPECT_EQ(l.lostCount(), 1);
  l.onState(1, 3.1, false);  // resumed
  EXPECT_EQ(l.recoveredCount(), 1);
  EXPECT_TRUE(l.lostPeers().empty());
  EXPECT_EQ(l.update(5.0).size(), 1u);
  EXPECT_EQ(l.lostCount(), 2);
}

TEST(TrackedVehicle, FollowsTheClockAndHovers) {
  sim::VehicleParams p;
  const Vec3 start(1, 2, 1);
  TrackedVehicle v(p, {}, start, 10.0, 500.0);
  const traj::UniformBspline rest(std::vector<Vec3>(4, start), 10.0, 0.15);
  EXPECT_EQ(v.advanceTo(10.0015, rest), 0);  // less than a period
  EXPECT_EQ(v.advanceTo(10.1, rest), 50);
  EXPECT_NEAR(v.time(), 10.1, 1e-9);
  EXPECT_EQ(v.advanceTo(11.1, rest, 100), 100);  // bounded catch-up
  EXPECT_GT(v.maxLagS(), 0.5);
  EXPECT_EQ(v.advanceTo(11.1, rest), 400);
  EXPECT_LT((v.position() - start).norm(), 1e-3);
  EXPECT_LT(v.maxTrackingError(), 1e-3);
}

traj::TrajectoryMsg committedMsg(int agent, std::uint64_t seq, double t0) {
  traj::TrajectoryMsg m;
  m.agent_id = agent;
  m.seq = seq;
  m.kind = traj::TrajectoryMsg::Kind::kCommitted;
  m.stamp_s = t0;
  m.start_time_s = t0;
  m.dt_s = 0.15;
  m.degree = 3;
  m.radius_m = 0.2;
  for (int i = 0; i < 8; ++i) m.control_points.emplace_back(0.1 * i, 0.0, 1.0);
  return m;
}

TEST(PeerStoreFaults, DeadPeersCommittedTrajectoryStaysAsObstacle) {
  swarm::PeerStore store(0, {});
  ASSERT_FALSE(store.insert(committedMsg(3, 1, 0.0), 0.0).has_value());
  store.expire(1000.0);  // the peer died long ago: only `new` entries expire
  const auto trajs = store.trajectories();
  ASSERT_EQ(trajs.size(), 1u);
  EXPECT_EQ(trajs[0].agent_id, 3);
  // At rest at its end point after the end of its trajectory.
  EXPECT_TRUE(
      trajs[0].traj.position(1000.0).isApprox(trajs[0].traj.position(trajs[0].traj.endTime())));
}

}  // namespace
}  // namespace swarmplan::runtime
