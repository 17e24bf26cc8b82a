// Network-free parts of the DDS layer: message codec, delay queue, latency statistics.
#include "swarmplan/dds/message_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "dds_test_util.h"
#include "swarmplan/dds/delay_queue.h"
#include "swarmplan/dds/latency_stats.h"

namespace swarmplan::dds {
namespace {

using swarmplan::testing::sampleMsg;
using Kind = traj::TrajectoryMsg::Kind;

TEST(DdsCodec, TrajectoryRoundTrip) {
  const traj::TrajectoryMsg msg = sampleMsg(7, 42, Kind::kCommitted, 12.5, 100);
  std::vector<double> scratch;
  TrajectorySample sample{};
  encode(msg, &scratch, &sample);
  EXPECT_EQ(sample.control_points._length, 300u);
  EXPECT_EQ(sample.kind, 1);
  EXPECT_FALSE(sample.control_points._release);
  traj::TrajectoryMsg back;
  EXPECT_EQ(decode(sample, DecodeLimits{}, &back), std::nullopt);
  EXPECT_EQ(back, msg);
}

TEST(DdsCodec, RejectsEachMalformedField) {
  const traj::TrajectoryMsg good = sampleMsg(3, 1, Kind::kNew, 1.0, 8);
  struct Case {
    const char* name;
    void (*mutate)(TrajectorySample*);
    RejectCategory category;
  };
  const Case cases[] = {
      {"negative id", [](TrajectorySample* s) { s->agent_id = -1; }, RejectCategory::kBadId},
      {"huge id", [](TrajectorySample* s) { s->agent_id = 100001; }, RejectCategory::kBadId},
      {"kind", [](TrajectorySample* s) { s->kind = 3; }, RejectCategory::kBadKind},
      {"shape", [](TrajectorySample* s) { s->control_points._length = 7; },
       RejectCategory::kBadShape},
      {"degree", [](TrajectorySample* s) { s->degree = 1 << 30; }, RejectCategory::kInvalid},
      {"nan point",
       [](TrajectorySample* s) {
         s->control_points._buffer[4] = std::numeric_limits<double>::quiet_NaN();
       },
       RejectCategory::kInvalid},
      {"inf stamp",
       [](TrajectorySample* s) { s->stamp_s = std::numeric_limits<double>::infinity(); },
       RejectCategory::kInvalid},
      {"zero dt", [](TrajectorySample* s) { s->dt_s = 0.0; }, RejectCategory::kInvalid},
      {"too few points", [](TrajectorySample* s) { s->control_points._length = 9; },
       RejectCategory::kInvalid},
  };
  for (const Case& c : cases) {
    std::vector<double> scratch;
    TrajectorySample sample{};
    encode(good, &scratch, &sample);
    c.mutate(&sample);
    traj::TrajectoryMsg out;
    const auto r = decode(sample, DecodeLimits{}, &out);
    ASSERT_TRUE(r.has_value()) << c.name;
    EXPECT_EQ(r->category, c.category) << c.name << ": " << r->reason;
  }
}

TEST(DdsCodec, RejectsMoreControlPointsThanTheLimit) {
  DecodeLimits limits;
  limits.trajectory.max_control_points = 10;
  std::vector<double> scratch;
  TrajectorySample sample{};
  encode(sampleMsg(3, 1, Kind::kNew, 1.0, 11), &scratch, &sample);
  traj::TrajectoryMsg out;
  const auto r = decode(sample, limits, &out);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->category, RejectCategory::kBadShape);
}

TEST(DdsCodec, DroneStateRoundTripAndRejection) {
  DroneStateMsg st;
  st.agent_id = 5;
  st.stamp_s = 3.0;
  st.position_m = Vec3(1, 2, 3);
  st.velocity_mps = Vec3(-1, 0.5, 0);
  st.status = DroneStateMsg::Status::kDone;
  DroneStateSample sample{};
  encode(st, &sample);
  DroneStateMsg back;
  EXPECT_EQ(decode(sample, DecodeLimits{}, &back), std::nullopt);
  EXPECT_EQ(back, st);
  sample.status = 9;
  ASSERT_TRUE(decode(sample, DecodeLimits{}, &back).has_value());
  sample.status = 1;
  sample.velocity[2] = std::numeric_limits<double>::quiet_NaN();
  const auto r = decode(sample, DecodeLimits{}, &back);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->category, RejectCategory::kInvalid);
}

TEST(DelayQueue, HoldsForFixedDelayPlusBoundedJitter) {
  DelayQueue<int> q(DelayOptions{.fixed_s = 0.1, .jitter_s = 0.05, .seed = 3});
  for (int i = 0; i < 200; ++i) q.push(i % 4, 10.0, i);
  EXPECT_TRUE(q.popDue(10.0999).empty());
  const auto next = q.nextReleaseS();
  ASSERT_TRUE(next.has_value());
  EXPECT_GE(*next, 10.1);
  const auto mid = q.popDue(10.125);
  EXPECT_GT(mid.size(), 0u);
  EXPECT_LT(mid.size(), 200u);
  const auto rest = q.popDue(10.15);
  EXPECT_EQ(mid.size() + rest.size(), 200u);
  EXPECT_EQ(q.size(), 0u);
}

TEST(DelayQueue, KeepsOrderPerSenderAndIsSeeded) {
  auto run = [](std::uint64_t seed) {
    DelayQueue<int> q(DelayOptions{.fixed_s = 0.0, .jitter_s = 1.0, .seed = seed});
    for (int i = 0; i < 100; ++i) q.push(i % 2, 0.01 * i, i);
    return q.popDue(100.0);
  };
  const auto out = run(11);
  ASSERT_EQ(out.size(), 100u);
  int last[2] = {-1, -1};
  for (int v : out) {
    EXPECT_GT(v, last[v % 2]) << "sender " << v % 2 << " reordered";
    last[v % 2] = v;
  }
  EXPECT_EQ(run(11), out);
  EXPECT_NE(run(12), out);
}

TEST(DelayQueue, NoDelayReleasesAtReceiveTime) {
  DelayQueue<int> q;
  q.push(1, 5.0, 1);
  EXPECT_EQ(q.popDue(5.0), std::vector<int>{1});
  EXPECT_THROW(DelayQueue<int>(DelayOptions{.fixed_s = -1.0}), UsageError);
}

TEST(LatencyStats, QuantilesOverWindowCountOverRun) {
  LatencyStats s(100);
  for (int i = 1; i <= 1000; ++i) s.add(i < 901 ? 1.0 : 0.001 * (i - 900));
  const LatencySummary sum = s.summary();
  EXPECT_EQ(sum.count, 1000u);
  EXPECT_NEAR(sum.p50_s, 0.0505, 1e-9);  // window holds 0.001 .. 0.100
  EXPECT_NEAR(sum.p99_s, 0.09901, 1e-9);
  EXPECT_DOUBLE_EQ(sum.max_s, 1.0);
  EXPECT_EQ(LatencyStats().summary().count, 0u);
}

}  // namespace
}  // namespace swarmplan::dds
