// minDistance and firstConflictTime skip samples by a bound (the boxes of the two segments'
// control points); they must find exactly what sampling every instant finds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "swarmplan/common/rng.h"
#include "swarmplan/traj/trajectory_distance.h"

namespace swarmplan::traj {
namespace {

UniformBspline randomSpline(Rng& rng, const Vec3& from, const Vec3& to, int n, double t0,
                            double dt) {
  Eigen::Matrix3Xd q(3, n);
  for (int i = 0; i < n; ++i) {
    const Vec3 base = from + (to - from) * (static_cast<double>(i) / (n - 1));
    for (int a = 0; a < 3; ++a) q(a, i) = base[a] + rng.uniform(-0.3, 0.3);
  }
  return UniformBspline(q, t0, dt);
}

/// Every sample of [t_from, t_to] at step_s, as the functions document them.
double bruteMinDistance(const UniformBspline& a, const UniformBspline& b, double t_from,
                        double t_to, double step_s) {
  double best = std::numeric_limits<double>::infinity();
  const int n = std::max(1, static_cast<int>(std::ceil((t_to - t_from) / step_s)));
  for (int k = 0; k <= n; ++k) {
    const double t = std::min(t_to, t_from + k * step_s);
    best = std::min(best, (a.position(t) - b.position(t)).norm());
  }
  return best;
}

std::optional<double> bruteFirstConflict(const UniformBspline& a, const UniformBspline& b,
                                         double t_from, double sep, double step_s) {
  const double t_to = std::max({a.endTime(), b.endTime(), t_from});
  const int n = std::max(1, static_cast<int>(std::ceil((t_to - t_from) / step_s)));
  for (int k = 0; k <= n; ++k) {
    const double t = std::min(t_to, t_from + k * step_s);
    if ((a.position(t) - b.position(t)).norm() < sep) return t;
  }
  return std::nullopt;
}

TEST(TrajectoryDistance, PrunedSamplingFindsWhatEverySampleFinds) {
  Rng rng(77);
  int conflicts_found = 0;
  int clear = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // Crossing, parallel and far pairs; different knot spans and start times, with the window
    // starting before, inside and after the splines (clamped evaluation).
    const double spread = trial % 4 == 0 ? 8.0 : 1.5;
    const Vec3 a0(rng.uniform(-spread, spread), rng.uniform(-spread, spread), 1.0);
    const Vec3 a1(rng.uniform(-spread, spread), rng.uniform(-spread, spread), 1.0);
    const Vec3 b0(rng.uniform(-spread, spread), rng.uniform(-spread, spread), 1.2);
    const Vec3 b1(rng.uniform(-spread, spread), rng.uniform(-spread, spread), 0.8);
    const UniformBspline a =
        randomSpline(rng, a0, a1, 4 + trial % 20, rng.uniform(0, 2), rng.uniform(0.05, 0.4));
    const UniformBspline b =
        randomSpline(rng, b0, b1, 4 + trial % 13, rng.uniform(0, 2), rng.uniform(0.05, 0.4));
    const double t_from = rng.uniform(-1, 4);
    const double t_to = t_from + rng.uniform(0, 5);
    const double step = trial % 3 == 0 ? 0.02 : rng.uniform(0.005, 0.3);
    EXPECT_EQ(minDistance(a, b, t_from, t_to, step), bruteMinDistance(a, b, t_from, t_to, step))
        << "trial " << trial;
    const double sep = rng.uniform(0.1, 1.5);
    const auto pruned = firstConflictTime(a, b, t_from, sep, step);
    const auto brute = bruteFirstConflict(a, b, t_from, sep, step);
    ASSERT_EQ(pruned.has_value(), brute.has_value()) << "trial " << trial;
    if (brute) {
      EXPECT_EQ(*pruned, *brute) << "trial " << trial;
      ++conflicts_found;
    } else {
      ++clear;
    }
  }
  EXPECT_GT(conflicts_found, 50);
  EXPECT_GT(clear, 50);
}

}  // namespace
}  // namespace swarmplan::traj
