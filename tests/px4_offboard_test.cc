// The PX4 pieces that need no PX4: frames, setpoints and the offboard sequence fed with what
// PX4 would answer (runtime/px4_frame.h, runtime/px4_offboard.h).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "swarmplan/runtime/lost_peer_hold.h"
#include "swarmplan/runtime/px4_frame.h"
#include "swarmplan/runtime/px4_offboard.h"

namespace swarmplan::runtime {
namespace {

TEST(Px4Frame, NedEnuAndTheLocalFrameAtTheStart) {
  EXPECT_TRUE(nedToEnu(Vec3(1, 2, 3)).isApprox(Vec3(2, 1, -3)));
  EXPECT_TRUE(enuToNed(nedToEnu(Vec3(1, 2, 3))).isApprox(Vec3(1, 2, 3)));
  EXPECT_NEAR(enuYawToNed(0.0), std::numbers::pi / 2, 1e-12);  // east
  EXPECT_NEAR(enuYawToNed(std::numbers::pi / 2), 0.0, 1e-12);  // north
  EXPECT_NEAR(nedYawToEnu(enuYawToNed(2.5)), 2.5, 1e-12);
  // PX4's origin 1 m above the ground where the vehicle stands (first odometry z = +1 down).
  const Px4LocalFrame f = Px4LocalFrame::under(Vec3(-4, 2, 1), 0.0, Vec3(0, 0, 1));
  EXPECT_TRUE(f.toWorld(Vec3(0, 0, 1)).isApprox(Vec3(-4, 2, 0)));  // on the ground
  EXPECT_TRUE(f.toWorld(Vec3(1, 0, 0)).isApprox(Vec3(-4, 3, 1)));  // 1 m north, origin height
  EXPECT_TRUE(f.toWorld(f.toLocal(Vec3(3, -1, 2))).isApprox(Vec3(3, -1, 2)));
}

TEST(Px4Frame, SetpointFollowsTheSplineWithYawAlongTheVelocity) {
  std::vector<Vec3> cps;
  for (int i = 0; i < 8; ++i) cps.emplace_back(0.0, 0.5 * i, 1.0);  // flying north
  const traj::UniformBspline b(cps, 0.0, 0.5);
  const Px4LocalFrame f = Px4LocalFrame::under(Vec3::Zero());
  double yaw = 0.0;
  const Px4Setpoint s = sampleSetpoint(b, 1.5, f, &yaw);
  EXPECT_NEAR(s.position_ned.x(), b.position(1.5).y(), 1e-6);  // north
  EXPECT_NEAR(s.position_ned.z(), -1.0, 1e-6);                 // 1 m up
  EXPECT_NEAR(s.velocity_ned.x(), 1.0, 1e-6);
  EXPECT_NEAR(s.yaw_ned, 0.0, 1e-9);  // heading north
  TrackingError e;
  for (double x : {0.1, 0.2, 0.3}) e.add(x);
  EXPECT_DOUBLE_EQ(e.max(), 0.3);
  EXPECT_GT(e.p99(), 0.29);
}

/// The answers of a healthy PX4 to the sequence, step by step.
struct FakePx4 {
  Px4Sequence seq{Px4SequenceOptions{}, Vec3(0, 0, -1), 0.0};
  Vec3 position = Vec3::Zero();
  Px4Status status{px4::kArmingStateDisarmed, 4, false, true};
  std::vector<Px4Command> sent;
  std::uint8_t arm_result = px4::kResultAccepted;
  std::uint8_t mode_result = px4::kResultAccepted;

  void tick(double t) {
    seq.onOdometry({t, position, Vec3::Zero()});
    seq.onStatus(status, t);
    for (const auto& c : seq.step(t)) {
      sent.push_back(c);
      std::uint8_t result = px4::kResultAccepted;
      if (c.command == px4::kCmdArmDisarm) {
        result = arm_result;
        if (result == px4::kResultAccepted) status.arming_state = px4::kArmingStateArmed;
      }
      if (c.command == px4::kCmdDoSetMode) {
        result = mode_result;
        if (result == px4::kResultAccepted) status.nav_state = px4::kNavStateOffboard;
      }
      seq.onAck({c.command, result}, t);
    }
  }
};

TEST(Px4Sequence, ConnectsStreamsSetsOffboardArmsClimbsAndLands) {
  FakePx4 p;
  double t = 0.0;
  for (; t < 3.0; t += 0.02) p.tick(t);
  ASSERT_EQ(p.seq.phase(), Px4Phase::kClimbing) << p.seq.error();
  ASSERT_GE(p.sent.size(), 2u);
  EXPECT_EQ(p.sent[0].command, px4::kCmdDoSetMode);
  EXPECT_EQ(p.sent[0].param2, 6.0F);  // offboard
  EXPECT_EQ(p.sent[1].command, px4::kCmdArmDisarm);
  EXPECT_LT(p.seq.climbSetpointNed(t).z(), 0.0);  // rising
  p.position = Vec3(0, 0, -1);                    // at the start
  p.tick(t += 0.02);
  EXPECT_EQ(p.seq.phase(), Px4Phase::kTracking);
  EXPECT_TRUE(p.seq.streaming());
  p.seq.land(t);
  p.tick(t += 0.02);
  EXPECT_EQ(p.sent.back().command, px4::kCmdNavLand);
  p.status.arming_state = px4::kArmingStateDisarmed;  // landed, auto-disarmed
  p.tick(t += 0.02);
  EXPECT_EQ(p.seq.phase(), Px4Phase::kLanded);
  EXPECT_TRUE(p.seq.finished());
}

TEST(Px4Sequence, ArmingDeniedIsAClearErrorAndTheVehicleStaysOnTheGround) {
  FakePx4 p;
  p.arm_result = 2;  // denied
  for (double t = 0.0; t < 3.0; t += 0.02) p.tick(t);
  EXPECT_TRUE(p.seq.failed());
  EXPECT_NE(p.seq.error().find("arming refused by PX4: denied"), std::string::npos)
      << p.seq.error();
  EXPECT_TRUE(p.seq.finished());  // disarmed: nothing more to do
  EXPECT_FALSE(p.seq.streaming());
}

TEST(Px4Sequence, ARejectedModeIsAClearErrorAndNothingArms) {
  FakePx4 p;
  p.mode_result = 3;  // unsupported
  for (double t = 0.0; t < 3.0; t += 0.02) p.tick(t);
  EXPECT_TRUE(p.seq.failed());
  EXPECT_NE(p.seq.error().find("PX4 rejected DO_SET_MODE offboard: unsupported"),
            std::string::npos)
      << p.seq.error();
  for (const auto& c : p.sent) EXPECT_NE(c.command, px4::kCmdArmDisarm);
}

TEST(Px4Sequence, ATemporarilyRejectedArmingIsRetriedThenRefused) {
  FakePx4 p;
  p.arm_result = px4::kResultTemporarilyRejected;
  for (double t = 0.0; t < 12.0; t += 0.02) p.tick(t);
  EXPECT_TRUE(p.seq.failed());
  EXPECT_NE(p.seq.error().find("arming refused by PX4: temporarily rejected after 5 attempts"),
            std::string::npos)
      << p.seq.error();
  int arms = 0;
  for (const auto& c : p.sent) arms += c.command == px4::kCmdArmDisarm ? 1 : 0;
  EXPECT_EQ(arms, 5);
}

TEST(Px4Sequence, NoOdometryMeansPx4NotFound) {
  Px4SequenceOptions o;
  o.connect_timeout_s = 2.0;
  Px4Sequence seq(o, Vec3(0, 0, -1), 0.0);
  for (double t = 0.0; t < 3.0; t += 0.1) EXPECT_TRUE(seq.step(t).empty());
  EXPECT_TRUE(seq.failed());
  EXPECT_NE(seq.error().find("PX4 not found"), std::string::npos) << seq.error();
}

TEST(Px4Sequence, LostOdometryInFlightLandsAndAFailsafeIsLeftToPx4) {
  FakePx4 p;
  double t = 0.0;
  for (; t < 3.0; t += 0.02) p.tick(t);
  p.position = Vec3(0, 0, -1);
  p.tick(t += 0.02);
  ASSERT_EQ(p.seq.phase(), Px4Phase::kTracking);
  const auto sent = p.seq.step(t + 1.0);  // a second without odometry
  EXPECT_TRUE(p.seq.failed());
  EXPECT_NE(p.seq.error().find("lost PX4's odometry"), std::string::npos) << p.seq.error();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].command, px4::kCmdNavLand);

  FakePx4 q;
  for (t = 0.0; t < 3.0; t += 0.02) q.tick(t);
  q.position = Vec3(0, 0, -1);
  q.tick(t += 0.02);
  q.status.failsafe = true;
  q.sent.clear();
  q.tick(t += 0.02);
  EXPECT_TRUE(q.seq.failed());
  EXPECT_NE(q.seq.error().find("failsafe"), std::string::npos) << q.seq.error();
  EXPECT_TRUE(q.sent.empty());  // PX4's failsafe flies it: no command of ours
}

TEST(LostPeerHolds, ALostPeerIsAStopWhereItWasLastHeardWithAWiderRadius) {
  LostPeerHolds holds(0.5, 0.3);
  EXPECT_FALSE(holds.holdFor(3, 10.0));
  holds.onState(4, Vec3(0, 0, 1));  // heard, but no trajectory of it: the default radius
  ASSERT_TRUE(holds.holdFor(4, 10.0));
  EXPECT_DOUBLE_EQ(holds.holdFor(4, 10.0)->radius_m, 0.8);
  traj::TrajectoryMsg m;
  m.agent_id = 3;
  m.seq = 41;
  m.radius_m = 0.7;
  holds.onTrajectory(m);
  holds.onState(3, Vec3(1, 2, 1));
  const auto h = holds.holdFor(3, 10.0);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->seq, 42u);
  EXPECT_EQ(h->kind, traj::TrajectoryMsg::Kind::kBrake);
  EXPECT_DOUBLE_EQ(h->radius_m, 1.2);
  EXPECT_FALSE(h->validate());
  const traj::UniformBspline b = h->toBspline();
  for (double t : {9.5, 10.0, 20.0}) EXPECT_TRUE(b.position(t).isApprox(Vec3(1, 2, 1))) << t;
}

}  // namespace
}  // namespace swarmplan::runtime
