#include "swarmplan/swarm/check_backoff.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace swarmplan::swarm {
namespace {

TEST(CheckBackoff, NoWaitAfterAFailureAgainstSomethingFinal) {
  CheckBackoff b(3);
  EXPECT_DOUBLE_EQ(b.afterFailure(false, 0.35), 0.0);
  EXPECT_EQ(b.inRow(), 0);
}

TEST(CheckBackoff, WaitsWithinAWindowThatDoublesToFourAndResetsOnAPass) {
  // The k-th failure in a row waits in [0, w_k) with w = 1, 2, 4, 4 windows: over many pairs of
  // drones the largest wait approaches w_k, the smallest 0, and two drones' waits differ.
  const double window = 0.2;
  for (int k = 1; k <= 5; ++k) {
    const double w = window * (k == 1 ? 1 : k == 2 ? 2 : 4);
    double lo = 1e9;
    double hi = 0.0;
    for (std::uint64_t seed = 0; seed < 400; ++seed) {
      CheckBackoff b(seed);
      double wait = 0.0;
      for (int i = 0; i < k; ++i) wait = b.afterFailure(true, window);
      EXPECT_EQ(b.inRow(), std::min(k, CheckBackoff::kMaxWindows));
      lo = std::min(lo, wait);
      hi = std::max(hi, wait);
      ASSERT_GE(wait, 0.0);
      ASSERT_LT(wait, w);
    }
    SCOPED_TRACE(k);
    EXPECT_LT(lo, 0.02 * w);
    EXPECT_GT(hi, 0.98 * w);
  }
  CheckBackoff b(1);
  (void)b.afterFailure(true, window);
  (void)b.afterFailure(true, window);
  b.onPass();
  EXPECT_EQ(b.inRow(), 0);
  EXPECT_LT(b.afterFailure(true, window), window);
}

TEST(CheckBackoff, SameSeedSameWaitsAndTwoDronesDrawApart) {
  CheckBackoff a(7);
  CheckBackoff same(7);
  CheckBackoff other(8);
  int differ = 0;
  for (int i = 0; i < 10; ++i) {
    const double wa = a.afterFailure(true, 0.35);
    EXPECT_DOUBLE_EQ(wa, same.afterFailure(true, 0.35));
    if (wa != other.afterFailure(true, 0.35)) ++differ;
  }
  EXPECT_EQ(differ, 10);
}

}  // namespace
}  // namespace swarmplan::swarm
