#include <gtest/gtest.h>

#include "swarmplan/bench/confidence.h"
#include "swarmplan/common/check.h"

namespace swarmplan::bench {
namespace {

// Hand-computed: p = 0.8, z^2 = 3.8416, centre = (0.8 + 0.19208) / 1.38416 = 0.716738,
// half = 1.96 / 1.38416 * sqrt(0.016 + 0.009604) = 0.226580.
TEST(BenchConfidence, WilsonEightOfTen) {
  const Interval i = wilsonInterval(8, 10);
  EXPECT_DOUBLE_EQ(i.estimate, 0.8);
  EXPECT_NEAR(i.lo, 0.490158, 1e-5);
  EXPECT_NEAR(i.hi, 0.943318, 1e-5);
}

TEST(BenchConfidence, WilsonAtTheEdges) {
  const Interval none = wilsonInterval(0, 10);
  EXPECT_NEAR(none.lo, 0.0, 1e-9);
  EXPECT_NEAR(none.hi, 0.277540, 1e-5);
  const Interval all = wilsonInterval(10, 10);
  EXPECT_NEAR(all.lo, 0.722460, 1e-5);
  EXPECT_NEAR(all.hi, 1.0, 1e-9);
  // 100 of 100 (a Table I cell): the interval still admits a few percent of collisions.
  EXPECT_NEAR(wilsonInterval(100, 100).lo, 0.963007, 1e-5);
  const Interval empty = wilsonInterval(0, 0);
  EXPECT_EQ(empty.lo, 0.0);
  EXPECT_EQ(empty.hi, 1.0);
  EXPECT_THROW((void)wilsonInterval(3, 2), UsageError);
}

// {1..5}: mean 3, s = sqrt(2.5), t_{0.975,4} = 2.7764, half = 2.7764 * 1.58114 / 2.23607.
TEST(BenchConfidence, MeanIntervalOfOneToFive) {
  const Interval i = meanInterval({1, 2, 3, 4, 5});
  EXPECT_DOUBLE_EQ(i.estimate, 3.0);
  EXPECT_NEAR(i.hi - 3.0, 1.96322, 1e-4);
  EXPECT_NEAR(3.0 - i.lo, 1.96322, 1e-4);
}

TEST(BenchConfidence, MeanIntervalDegenerateInputs) {
  const Interval one = meanInterval({4.5});
  EXPECT_EQ(one.lo, 4.5);
  EXPECT_EQ(one.hi, 4.5);
  const Interval same = meanInterval({2, 2, 2});
  EXPECT_DOUBLE_EQ(same.lo, 2.0);
  EXPECT_DOUBLE_EQ(same.hi, 2.0);
  EXPECT_EQ(meanInterval({}).estimate, 0.0);
}

TEST(BenchConfidence, StudentTQuantiles) {
  EXPECT_NEAR(studentT975(1), 12.7062, 1e-4);
  EXPECT_NEAR(studentT975(9), 2.2622, 1e-4);
  EXPECT_NEAR(studentT975(30), 2.0423, 1e-4);
  // Table values beyond the exact table: the expansion.
  EXPECT_NEAR(studentT975(40), 2.0211, 2e-4);
  EXPECT_NEAR(studentT975(60), 2.0003, 2e-4);
  EXPECT_NEAR(studentT975(99), 1.9842, 2e-4);
  EXPECT_NEAR(studentT975(100000), 1.95998, 1e-4);
  EXPECT_THROW((void)studentT975(0), UsageError);
}

}  // namespace
}  // namespace swarmplan::bench
