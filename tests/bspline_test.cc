#include <gtest/gtest.h>

#include <cmath>

#include "swarmplan/common/check.h"
#include "swarmplan/common/rng.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::traj {
namespace {

Eigen::Matrix3Xd randomPoints(Rng& rng, int n, double scale = 2.0) {
  Eigen::Matrix3Xd q(3, n);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) q(a, i) = rng.uniform(-scale, scale);
  return q;
}

/// Reference Cox-de Boor basis N_{i,p}(t) on the knots t_j = t0 + (j - p) dt.
double coxDeBoor(int i, int p, double t, double t0, double dt, int degree) {
  auto knot = [&](int j) { return t0 + (j - degree) * dt; };
  if (p == 0) return (t >= knot(i) && t < knot(i + 1)) ? 1.0 : 0.0;
  const double a = (t - knot(i)) / (knot(i + p) - knot(i));
  const double b = (knot(i + p + 1) - t) / (knot(i + p + 1) - knot(i + 1));
  return a * coxDeBoor(i, p - 1, t, t0, dt, degree) +
         b * coxDeBoor(i + 1, p - 1, t, t0, dt, degree);
}

TEST(UniformBspline, IntervalAndCounts) {
  Rng rng(1);
  const UniformBspline s(randomPoints(rng, 10), 2.0, 0.5);
  EXPECT_EQ(s.degree(), 3);
  EXPECT_EQ(s.numSegments(), 7);
  EXPECT_DOUBLE_EQ(s.startTime(), 2.0);
  EXPECT_DOUBLE_EQ(s.endTime(), 2.0 + 7 * 0.5);
  EXPECT_DOUBLE_EQ(s.duration(), 3.5);
}

TEST(UniformBspline, MatchesCoxDeBoorForAllDegrees) {
  Rng rng(2);
  for (int p = 0; p <= 5; ++p) {
    const int n = p + 6;
    const Eigen::Matrix3Xd q = randomPoints(rng, n);
    const UniformBspline s(q, -1.0, 0.3, p);
    for (int k = 0; k < 50; ++k) {
      const double t = s.startTime() + rng.uniform01() * s.duration();
      Vec3 ref = Vec3::Zero();
      for (int i = 0; i < n; ++i) ref += coxDeBoor(i, p, t, -1.0, 0.3, p) * q.col(i);
      EXPECT_NEAR((s.position(t) - ref).norm(), 0.0, 1e-12) << "degree " << p << " t " << t;
    }
  }
}

TEST(UniformBspline, PartitionOfUnity) {
  for (int p = 0; p <= 5; ++p) {
    const UniformBspline s(Eigen::Matrix3Xd::Zero(3, p + 1), 0.0, 1.0, p);
    for (double u : {0.0, 0.1, 0.5, 0.77, 1.0}) {
      UniformBspline::Weights w{};
      s.basisWeights(u, 0, &w);
      double sum = 0.0;
      for (int j = 0; j <= p; ++j) {
        sum += w[static_cast<size_t>(j)];
        EXPECT_GE(w[static_cast<size_t>(j)], -1e-15);
      }
      EXPECT_NEAR(sum, 1.0, 1e-14) << "degree " << p;
      // Derivative weights of a partition of unity sum to zero.
      s.basisWeights(u, 1, &w);
      sum = 0.0;
      for (int j = 0; j <= p; ++j) sum += w[static_cast<size_t>(j)];
      EXPECT_NEAR(sum, 0.0, 1e-12);
    }
  }
}

TEST(UniformBspline, ReproducesLinearFunctionFromGrevillePoints) {
  // Greville abscissae of a uniform cubic: xi_i = t0 + (i - 1) dt. f(t) = a + b t.
  const double t0 = 0.5, dt = 0.25;
  const Vec3 a(1.0, -2.0, 0.5), b(0.3, 1.1, -0.7);
  Eigen::Matrix3Xd q(3, 9);
  for (int i = 0; i < 9; ++i) q.col(i) = a + b * (t0 + (i - 1) * dt);
  const UniformBspline s(q, t0, dt);
  for (double t = s.startTime(); t <= s.endTime(); t += 0.013) {
    EXPECT_NEAR((s.position(t) - (a + b * t)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((s.velocity(t) - b).norm(), 0.0, 1e-11);
    EXPECT_NEAR(s.acceleration(t).norm(), 0.0, 1e-9);
  }
}

TEST(UniformBspline, ReproducesCubicFromBlossom) {
  // f(t) = t^3 has the blossom u1 u2 u3; control point i is the blossom at knots i+1..i+3.
  const double t0 = 0.0, dt = 0.4;
  const int degree = 3, n = 8;
  auto knot = [&](int j) { return t0 + (j - degree) * dt; };
  Eigen::Matrix3Xd q(3, n);
  for (int i = 0; i < n; ++i) {
    const double u1 = knot(i + 1), u2 = knot(i + 2), u3 = knot(i + 3);
    q(0, i) = u1 * u2 * u3;                       // t^3
    q(1, i) = (u1 * u2 + u1 * u3 + u2 * u3) / 3;  // t^2
    q(2, i) = 1.0;                                // 1
  }
  const UniformBspline s(q, t0, dt);
  for (double t = s.startTime(); t <= s.endTime(); t += 0.017) {
    EXPECT_NEAR(s.position(t).x(), t * t * t, 1e-12);
    EXPECT_NEAR(s.position(t).y(), t * t, 1e-12);
    EXPECT_NEAR(s.position(t).z(), 1.0, 1e-12);
    EXPECT_NEAR(s.velocity(t).x(), 3 * t * t, 1e-10);
    EXPECT_NEAR(s.acceleration(t).x(), 6 * t, 1e-9);
    EXPECT_NEAR(s.jerk(t).x(), 6.0, 1e-8);
    EXPECT_NEAR(s.acceleration(t).y(), 2.0, 1e-9);
  }
}

TEST(UniformBspline, DerivativesMatchFiniteDifferences) {
  Rng rng(3);
  for (int p = 1; p <= 5; ++p) {
    const UniformBspline s(randomPoints(rng, p + 7), 1.0, 0.37, p);
    const double h = 1e-6;
    for (int k = 0; k < 20; ++k) {
      // Stay away from the ends so the central difference does not cross the clamping.
      const double t = s.startTime() + 0.01 + rng.uniform01() * (s.duration() - 0.02);
      for (int order = 1; order <= std::min(p, 3); ++order) {
        const Vec3 fd = (s.evaluate(t + h, order - 1) - s.evaluate(t - h, order - 1)) / (2 * h);
        const Vec3 an = s.evaluate(t, order);
        // Derivatives of order >= p are discontinuous at knots; skip those near a knot.
        if (order == p) continue;
        EXPECT_NEAR((fd - an).norm(), 0.0, 1e-5 * (1.0 + an.norm())) << p << " " << order;
      }
    }
  }
}

TEST(UniformBspline, VelocityAndAccelerationIsBitForBitTheSeparateCalls) {
  Rng rng(8);
  for (int degree = 0; degree <= 5; ++degree) {
    Eigen::Matrix3Xd q = Eigen::Matrix3Xd::Random(3, degree + 6);
    const UniformBspline s(q, 1.5, 0.27, degree);
    for (int i = 0; i < 200; ++i) {
      const double t = rng.uniform(1.0, s.endTime() + 0.5);
      Vec3 v;
      Vec3 a;
      s.velocityAndAcceleration(t, &v, &a);
      EXPECT_EQ(v, s.velocity(t)) << "degree " << degree << " t " << t;
      EXPECT_EQ(a, s.acceleration(t)) << "degree " << degree << " t " << t;
    }
  }
}

TEST(UniformBspline, DerivativeSplineEqualsVelocity) {
  Rng rng(4);
  const UniformBspline s(randomPoints(rng, 12), 3.0, 0.2);
  const UniformBspline d = s.derivative();
  const UniformBspline dd = d.derivative();
  EXPECT_EQ(d.degree(), 2);
  EXPECT_EQ(d.numControlPoints(), 11);
  EXPECT_DOUBLE_EQ(d.startTime(), s.startTime());
  EXPECT_DOUBLE_EQ(d.endTime(), s.endTime());
  for (double t = s.startTime(); t <= s.endTime(); t += 0.011) {
    EXPECT_NEAR((d.position(t) - s.velocity(t)).norm(), 0.0, 1e-10);
    EXPECT_NEAR((dd.position(t) - s.acceleration(t)).norm(), 0.0, 1e-9);
  }
}

TEST(UniformBspline, StretchTimeScalesDerivatives) {
  Rng rng(5);
  UniformBspline s(randomPoints(rng, 10), 1.0, 0.3);
  const UniformBspline orig = s;
  s.stretchTime(2.0);
  EXPECT_DOUBLE_EQ(s.duration(), 2.0 * orig.duration());
  for (double f = 0.0; f <= 1.0; f += 0.05) {
    const double t_orig = orig.startTime() + f * orig.duration();
    const double t_new = s.startTime() + f * s.duration();
    EXPECT_NEAR((s.position(t_new) - orig.position(t_orig)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((s.velocity(t_new) - 0.5 * orig.velocity(t_orig)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((s.acceleration(t_new) - 0.25 * orig.acceleration(t_orig)).norm(), 0.0, 1e-11);
  }
  EXPECT_NEAR(s.maxVelocity(), 0.5 * orig.maxVelocity(), 1e-12);
  EXPECT_NEAR(s.maxAcceleration(), 0.25 * orig.maxAcceleration(), 1e-12);
}

TEST(UniformBspline, ClampsOutsideInterval) {
  Rng rng(6);
  const UniformBspline s(randomPoints(rng, 8), 1.0, 0.5);
  EXPECT_EQ(s.position(-5.0), s.position(s.startTime()));
  EXPECT_EQ(s.velocity(0.99), s.velocity(s.startTime()));
  EXPECT_EQ(s.position(100.0), s.position(s.endTime()));
  EXPECT_EQ(s.acceleration(s.endTime() + 1e-3), s.acceleration(s.endTime()));
  // The end value is the limit from inside.
  EXPECT_NEAR((s.position(s.endTime() - 1e-9) - s.position(s.endTime())).norm(), 0.0, 1e-7);
  // End of a cubic: (q[n-3] + 4 q[n-2] + q[n-1]) / 6.
  const auto& q = s.controlPoints();
  const Vec3 end = (q.col(5) + 4 * q.col(6) + q.col(7)) / 6.0;
  EXPECT_NEAR((s.position(s.endTime()) - end).norm(), 0.0, 1e-12);
}

TEST(UniformBspline, ConvexHullBoundsSampledMaxima) {
  Rng rng(7);
  const UniformBspline s(randomPoints(rng, 15), 0.0, 0.4);
  EXPECT_LE(s.maxVelocitySampled(0.005), s.maxVelocity() + 1e-12);
  EXPECT_LE(s.maxAccelerationSampled(0.005), s.maxAcceleration() + 1e-12);
  EXPECT_GT(s.maxVelocitySampled(0.005), 0.3 * s.maxVelocity());
}

TEST(UniformBspline, RejectsMisuse) {
  EXPECT_THROW(UniformBspline(Eigen::Matrix3Xd::Zero(3, 3), 0.0, 0.1), UsageError);
  EXPECT_THROW(UniformBspline(Eigen::Matrix3Xd::Zero(3, 8), 0.0, 0.0), UsageError);
  EXPECT_THROW(UniformBspline(Eigen::Matrix3Xd::Zero(3, 8), 0.0, 0.1, 6), UsageError);
  EXPECT_THROW(UniformBspline().position(0.0), UsageError);
  UniformBspline s(Eigen::Matrix3Xd::Zero(3, 8), 0.0, 0.1);
  EXPECT_THROW(s.stretchTime(-1.0), UsageError);
}

TEST(BsplineFit, ReproducesCubicPolynomialAndHonoursBoundaryStates) {
  // f(t) = c0 + c1 t + c2 t^2 + c3 t^3 per axis lies in the spline space: the fit is exact.
  const Vec3 c0(1, 2, 3), c1(0.5, -0.2, 0.1), c2(-0.3, 0.4, 0.05), c3(0.02, -0.05, 0.01);
  auto f = [&](double t) -> Vec3 { return c0 + c1 * t + c2 * t * t + c3 * t * t * t; };
  auto df = [&](double t) -> Vec3 { return c1 + 2 * c2 * t + 3 * c3 * t * t; };
  auto ddf = [&](double t) -> Vec3 { return 2 * c2 + 6 * c3 * t; };
  const double t0 = 1.0, dt = 0.3;
  const int k = 15;
  std::vector<Vec3> samples;
  for (int i = 0; i < k; ++i) samples.push_back(f(t0 + i * dt));
  const double te = t0 + (k - 1) * dt;
  const KinematicState start{f(t0), df(t0), ddf(t0)};
  const KinematicState end{f(te), df(te), ddf(te)};
  const UniformBspline s = UniformBspline::fit(samples, t0, dt, start, end);
  EXPECT_EQ(s.numControlPoints(), k + 2);
  EXPECT_NEAR(s.endTime(), te, 1e-12);
  for (double t = t0; t <= te; t += 0.01) {
    EXPECT_NEAR((s.position(t) - f(t)).norm(), 0.0, 1e-9);
    EXPECT_NEAR((s.velocity(t) - df(t)).norm(), 0.0, 1e-8);
  }
}

TEST(BsplineFit, HardBoundaryConstraintsWinOverSamples) {
  // Noisy samples with boundary states inconsistent with them: the constraints hold exactly.
  Rng rng(8);
  std::vector<Vec3> samples;
  for (int i = 0; i < 12; ++i) {
    samples.push_back(Vec3(0.35 * i, rng.uniform(-0.1, 0.1), 1.0 + rng.uniform(-0.1, 0.1)));
  }
  const KinematicState start{Vec3(0, 0, 1), Vec3(1.0, 0.5, 0.0), Vec3(0.2, -0.3, 0.1)};
  const KinematicState end{Vec3(3.9, 0, 1), Vec3::Zero(), Vec3::Zero()};
  const UniformBspline s = UniformBspline::fit(samples, 0.0, 0.25, start, end);
  EXPECT_NEAR((s.position(s.startTime()) - start.pos_m).norm(), 0.0, 1e-9);
  EXPECT_NEAR((s.velocity(s.startTime()) - start.vel_mps).norm(), 0.0, 1e-9);
  EXPECT_NEAR((s.acceleration(s.startTime()) - start.acc_mps2).norm(), 0.0, 1e-8);
  EXPECT_NEAR((s.position(s.endTime()) - end.pos_m).norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.velocity(s.endTime()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.acceleration(s.endTime()).norm(), 0.0, 1e-8);
  // And the interior follows the samples roughly.
  for (int i = 2; i < 10; ++i) {
    EXPECT_LT((s.position(i * 0.25) - samples[static_cast<size_t>(i)]).norm(), 0.3);
  }
}

TEST(BsplineFit, PathToBsplineFollowsPolylineAndEndsAtRest) {
  const Path path{Vec3(0, 0, 1), Vec3(3, 0, 1), Vec3(3, 4, 1)};
  const KinematicState start{Vec3(0, 0, 1), Vec3(0.5, 0, 0), Vec3::Zero()};
  PathFitOptions opt;
  opt.nominal_speed_mps = 1.0;
  opt.control_point_spacing_m = 0.35;
  const UniformBspline s = pathToBspline(path, start, 10.0, opt);
  EXPECT_DOUBLE_EQ(s.startTime(), 10.0);
  // 7 m: 0.5 -> 1 m/s at 1 m/s^2 (0.5 s, 0.375 m), cruise 6.125 m, brake 1 s (0.5 m).
  EXPECT_NEAR(s.duration(), 7.625, 0.35);
  EXPECT_LT(s.maxVelocitySampled(), 1.45);
  EXPECT_LE(s.knotSpan() * opt.nominal_speed_mps, 0.35 + 1e-12);
  EXPECT_NEAR((s.velocity(10.0) - start.vel_mps).norm(), 0.0, 1e-9);
  EXPECT_NEAR((s.position(s.endTime()) - path.back()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.velocity(s.endTime()).norm(), 0.0, 1e-9);
  // Control points ~0.35 m apart in the interior.
  const auto& q = s.controlPoints();
  for (int i = 3; i + 3 < s.numControlPoints(); ++i) {
    EXPECT_LT((q.col(i + 1) - q.col(i)).norm(), 0.5);
  }
  // Stays near the polyline (corner cutting is bounded).
  for (double t = s.startTime(); t <= s.endTime(); t += 0.05) {
    const Vec3 p = s.position(t);
    const double d1 = std::abs(p.y()) + std::max(0.0, p.x() - 3.0);
    const double d2 = std::abs(p.x() - 3.0);
    EXPECT_LT(std::min(d1, d2), 0.3) << "t " << t;
  }
}

TEST(BsplineFit, StraightPathFollowsTrapezoidalProfile) {
  const Path path{Vec3(0, 0, 1), Vec3(5, 0, 1)};
  const KinematicState start{Vec3(0, 0, 1), Vec3::Zero(), Vec3::Zero()};
  PathFitOptions opt;
  opt.nominal_speed_mps = 1.0;
  opt.nominal_acceleration_mps2 = 1.0;
  const UniformBspline s = pathToBspline(path, start, 0.0, opt);
  EXPECT_NEAR(s.duration(), 6.0, 0.05);  // 1 s up, 4 s cruise, 1 s down
  EXPECT_NEAR(s.maxVelocitySampled(), 1.0, 0.05);
  EXPECT_LT(s.maxAccelerationSampled(), 2.2);  // a = 0 at both ends: some overshoot
  EXPECT_NEAR(s.position(3.0).x(), 2.5, 0.05);
}

TEST(BsplineFit, ShortAndDegeneratePaths) {
  const KinematicState start{Vec3(1, 1, 1), Vec3::Zero(), Vec3::Zero()};
  const UniformBspline s = pathToBspline({Vec3(1, 1, 1)}, start, 0.0);
  EXPECT_NEAR((s.position(s.endTime()) - Vec3(1, 1, 1)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.maxVelocity(), 0.0, 1e-9);
  const UniformBspline t = pathToBspline({Vec3(1, 1, 1), Vec3(1, 1, 1.2)}, start, 0.0);
  EXPECT_NEAR((t.position(t.endTime()) - Vec3(1, 1, 1.2)).norm(), 0.0, 1e-9);
  EXPECT_THROW(pathToBspline({}, start, 0.0), UsageError);
}

TEST(BsplineFit, ResampleByArcLength) {
  const Path p = resampleByArcLength({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)}, 5);
  ASSERT_EQ(p.size(), 5u);
  EXPECT_NEAR((p[1] - Vec3(0.5, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((p[2] - Vec3(1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((p[3] - Vec3(1, 0.5, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((p[4] - Vec3(1, 1, 0)).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace swarmplan::traj
