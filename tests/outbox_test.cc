// What an Agent publishes (swarm/outbox.h): the first announcement, `new`, `committed` and
// brake messages with one sequence, the periodic republication, and the trimming of the
// committed trajectory and of messages to history_s.
#include "swarmplan/swarm/outbox.h"

#include <gtest/gtest.h>

#include <vector>

namespace swarmplan::swarm {
namespace {

using traj::TrajectoryMsg;
using traj::UniformBspline;
using Kind = TrajectoryMsg::Kind;

/// East along y = 0 at 1 m/s, at x = 0 at t = 0, to rest at x = 6 (knot span 0.15 s).
UniformBspline cruise() {
  std::vector<Vec3> q;
  for (int i = -2; i <= 40; ++i) q.emplace_back(0.15 * i, 0.0, 1.0);
  for (int k = 0; k < 2; ++k) q.push_back(q.back());
  return UniformBspline(q, -0.15, 0.15);
}

OutboxOptions options(double republish_period_s = 0.0) {
  OutboxOptions o;
  o.id = 7;
  o.radius_m = 0.25;
  o.history_s = 1.0;
  o.republish_period_s = republish_period_s;
  return o;
}

TEST(Outbox, AnnouncesTheHoverOnceAndNumbersEveryMessage) {
  Outbox box(options(), 0.0);
  const UniformBspline hover(std::vector<Vec3>(4, Vec3(1, 2, 3)), 0.0, 0.15);
  std::vector<TrajectoryMsg> out;
  box.publishOpening(hover, 0.0, &out);
  box.publishOpening(hover, 0.01, &out);  // announced already: nothing
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].kind, Kind::kCommitted);
  EXPECT_EQ(out[0].agent_id, 7);
  EXPECT_DOUBLE_EQ(out[0].radius_m, 0.25);
  box.publishNew(cruise(), 0.1, &out);
  box.publishCommitted(cruise(), 0.2, &out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[1].kind, Kind::kNew);
  EXPECT_EQ(out[2].kind, Kind::kCommitted);
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i].seq, i + 1);
  EXPECT_EQ(box.published(), 3);
  EXPECT_EQ(box.lastSeq(), 3u);
}

TEST(Outbox, AQueuedBrakeGoesOutOnceAtTheNextOpening) {
  Outbox box(options(), 0.0);
  std::vector<TrajectoryMsg> out;
  box.queueBrake();
  EXPECT_TRUE(box.brakeQueued());
  box.publishOpening(cruise(), 0.5, &out);  // the brake replaces the first announcement
  box.publishOpening(cruise(), 0.6, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].kind, Kind::kBrake);
  EXPECT_FALSE(box.brakeQueued());
}

TEST(Outbox, RepublishesWhenNothingWentOutAsCommittedForAPeriod) {
  Outbox box(options(0.5), 0.0);
  std::vector<TrajectoryMsg> out;
  EXPECT_FALSE(box.republishIfDue(cruise(), 0.4, false, &out));
  EXPECT_TRUE(box.republishIfDue(cruise(), 0.5, false, &out));  // from t0 = 0
  EXPECT_FALSE(box.republishIfDue(cruise(), 0.6, false, &out));
  box.publishNew(cruise(), 0.9, &out);  // a `new` one does not restart the period
  EXPECT_FALSE(box.republishIfDue(cruise(), 1.0, true, &out));  // never under the delay check
  EXPECT_TRUE(box.republishIfDue(cruise(), 1.0, false, &out));
  box.publishCommitted(cruise(), 1.2, &out);  // a committed one does
  EXPECT_FALSE(box.republishIfDue(cruise(), 1.6, false, &out));
  EXPECT_TRUE(box.republishIfDue(cruise(), 1.7, false, &out));
  EXPECT_EQ(box.republished(), 3);
  ASSERT_EQ(out.size(), 5u);  // republished, new, republished, committed, republished
  EXPECT_EQ(out[2].kind, Kind::kCommitted);
  EXPECT_DOUBLE_EQ(out[4].stamp_s, 1.7);
}

TEST(Outbox, WithoutAPeriodItNeverRepublishes) {
  Outbox box(options(0.0), 0.0);
  std::vector<TrajectoryMsg> out;
  for (double t = 0.0; t < 5.0; t += 0.5)
    EXPECT_FALSE(box.republishIfDue(cruise(), t, false, &out));
  EXPECT_TRUE(out.empty());
}

TEST(Outbox, TrimHistoryDropsKnotsBehindHistoryAndKeepsTheShape) {
  const UniformBspline full = cruise();
  UniformBspline c = full;
  trimHistory(&c, 3.0, 1.0);
  EXPECT_LT(c.numControlPoints(), full.numControlPoints());
  EXPECT_LE(c.startTime(), 2.0 + 1e-9);
  EXPECT_GT(c.startTime(), 2.0 - 0.15 - 1e-9);
  for (double t = 2.0; t <= full.endTime(); t += 0.05) {
    EXPECT_LT((c.position(t) - full.position(t)).norm(), 1e-12) << t;
  }
  UniformBspline early = full;
  trimHistory(&early, 0.5, 1.0);  // nothing is older than history_s yet
  EXPECT_EQ(early.numControlPoints(), full.numControlPoints());
  UniformBspline late = full;
  trimHistory(&late, 100.0, 1.0);  // a spline keeps degree + 1 control points
  EXPECT_EQ(late.numControlPoints(), 4);
  EXPECT_LT((late.position(100.0) - full.position(full.endTime())).norm(), 1e-12);
}

TEST(Outbox, MessagesOfAnOldTrajectoryGoOutTrimmed) {
  const UniformBspline full = cruise();  // starts at -0.15 s
  const UniformBspline same = trimmedForMessage(full, 1.0, 1.0);
  EXPECT_EQ(same.numControlPoints(), full.numControlPoints());  // recent enough: as it is
  const double now = 20.0;  // long after the trajectory came to rest (~6 s)
  const UniformBspline t = trimmedForMessage(full, now, 1.0);
  EXPECT_GE(t.startTime(), now - 2.0 - 0.15 - 1e-9);
  EXPECT_LE(t.startTime(), now - 2.0 + 1e-9);
  EXPECT_GE(t.endTime(), now);
  EXPECT_LT((t.position(now) - full.position(full.endTime())).norm(), 1e-12);
  Outbox box(options(), 0.0);
  const TrajectoryMsg m = box.make(full, Kind::kCommitted, now);
  EXPECT_NEAR(m.start_time_s, t.startTime(), 1e-12);
  EXPECT_DOUBLE_EQ(m.stamp_s, now);
}

}  // namespace
}  // namespace swarmplan::swarm
