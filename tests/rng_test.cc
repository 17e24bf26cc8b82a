#include "swarmplan/common/rng.h"

#include <gtest/gtest.h>

#include <cmath>

#include "swarmplan/common/stats.h"

namespace swarmplan {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
}

TEST(Rng, Mt19937_64ReferenceValue) {
  // The C++ standard fixes the 10000th output of a default-seeded mt19937_64.
  Rng r(5489u);
  std::uint64_t v = 0;
  for (int i = 0; i < 10000; ++i) v = r.next();
  EXPECT_EQ(v, 9981545732273789042ULL);
}

TEST(Rng, UniformAndNormalMoments) {
  Rng r(7);
  double s = 0, s2 = 0, n = 0, n2 = 0;
  const int count = 200000;
  for (int i = 0; i < count; ++i) {
    const double u = r.uniform(-1.0, 3.0);
    ASSERT_GE(u, -1.0);
    ASSERT_LT(u, 3.0);
    s += u;
    s2 += u * u;
    const double g = r.normal(2.0, 0.5);
    n += g;
    n2 += g * g;
  }
  EXPECT_NEAR(s / count, 1.0, 0.02);
  EXPECT_NEAR(s2 / count - 1.0, 16.0 / 12.0, 0.02);
  EXPECT_NEAR(n / count, 2.0, 0.01);
  EXPECT_NEAR(std::sqrt(n2 / count - 4.0), 0.5, 0.01);
}

TEST(Rng, UniformIntCoversRangeInclusive) {
  Rng r(3);
  int hits[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 5000; ++i) ++hits[r.uniformInt(10, 14) - 10];
  for (int h : hits) EXPECT_GT(h, 800);
}

TEST(Stats, Quantiles) {
  EXPECT_DOUBLE_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0, 3.0, 4.0}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile({}, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0}, 1.0), 2.0);
}

}  // namespace
}  // namespace swarmplan
