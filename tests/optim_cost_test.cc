#include <gtest/gtest.h>

#include <functional>

#include "analytic_fields.h"
#include "swarmplan/common/check.h"
#include "swarmplan/common/rng.h"
#include "swarmplan/optim/cost_terms.h"
#include "swarmplan/optim/trajectory_cost.h"

namespace swarmplan::optim {
namespace {

using testing::PlaneField;
using testing::SpheresField;
using traj::PeerTrajectory;
using traj::UniformBspline;

/// Random control points along a line from `from` to `to` with uniform jitter.
Eigen::Matrix3Xd randomAlong(Rng& rng, const Vec3& from, const Vec3& to, int n, double jitter) {
  Eigen::Matrix3Xd q(3, n);
  for (int i = 0; i < n; ++i) {
    const Vec3 base = from + (to - from) * (static_cast<double>(i) / (n - 1));
    for (int a = 0; a < 3; ++a) q(a, i) = base[a] + rng.uniform(-jitter, jitter);
  }
  return q;
}

/// Checks the analytic gradient of f against central differences: relative error < 1e-5.
/// f(spline, grad) returns the cost and adds its gradient (scale 1) to grad.
void expectGradientMatches(const UniformBspline& spline,
                           const std::function<double(const UniformBspline&, Eigen::Matrix3Xd*)>& f,
                           const char* what) {
  Eigen::Matrix3Xd analytic = Eigen::Matrix3Xd::Zero(3, spline.numControlPoints());
  const double value = f(spline, &analytic);
  ASSERT_GT(value, 0.0) << what << ": hinge not active, the test would be vacuous";
  ASSERT_GT(analytic.norm(), 0.0) << what;
  Eigen::Matrix3Xd numeric(3, spline.numControlPoints());
  UniformBspline probe = spline;
  Eigen::Matrix3Xd q = spline.controlPoints();
  for (int i = 0; i < q.cols(); ++i) {
    for (int a = 0; a < 3; ++a) {
      const double h = 1e-6 * std::max(1.0, std::abs(q(a, i)));
      const double orig = q(a, i);
      q(a, i) = orig + h;
      probe.setControlPoints(q);
      const double fp = f(probe, nullptr);
      q(a, i) = orig - h;
      probe.setControlPoints(q);
      const double fm = f(probe, nullptr);
      q(a, i) = orig;
      numeric(a, i) = (fp - fm) / (2 * h);
    }
  }
  const double rel = (numeric - analytic).norm() / analytic.norm();
  EXPECT_LT(rel, 1e-5) << what << ": analytic\n" << analytic << "\nnumeric\n" << numeric;
}

TEST(OptimCost, SmoothnessValueAndGradient) {
  // Control points on a parabola have zero third differences; a cubic has constant ones.
  Eigen::Matrix3Xd q(3, 8);
  for (int i = 0; i < 8; ++i) q.col(i) = Vec3(i, i * i, i * i * i);
  // Third difference of i^3 is 6, of i^2 and i zero: 5 terms of 36.
  EXPECT_NEAR(smoothnessCost(q, 1.0, nullptr), 5 * 36.0, 1e-9);
  Rng rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const UniformBspline s(randomAlong(rng, Vec3(0, 0, 1), Vec3(5, 1, 1), 20, 0.3), 0.0, 0.2);
    expectGradientMatches(
        s,
        [](const UniformBspline& sp, Eigen::Matrix3Xd* g) {
          return smoothnessCost(sp.controlPoints(), 1.0, g);
        },
        "J_s");
  }
}

TEST(OptimCost, ObstacleValueAndGradient) {
  const SpheresField field({{Vec3(2.5, 0.2, 1.0), 1.0}});
  CostOptions o;
  o.safe_distance_m = 0.5;
  // A single control point at distance 0.2 from the surface: (0.5 - 0.2)^2.
  {
    Eigen::Matrix3Xd q = Eigen::Matrix3Xd::Zero(3, 4);
    for (int i = 0; i < 4; ++i) q.col(i) = Vec3(20 + i, 0, 0);
    q.col(0) = Vec3(2.5 + 1.2, 0.2, 1.0);
    const UniformBspline s(q, 0.0, 0.1);
    EXPECT_NEAR(obstacleCost(s, field, o, 1.0, nullptr), 0.09, 1e-12);
  }
  Rng rng(12);
  for (int samples : {0, 3}) {
    o.obstacle_samples_per_segment = samples;
    for (int trial = 0; trial < 5; ++trial) {
      const UniformBspline s(randomAlong(rng, Vec3(0, 0, 1), Vec3(5, 0, 1), 16, 0.4), 0.0, 0.2);
      expectGradientMatches(
          s,
          [&](const UniformBspline& sp, Eigen::Matrix3Xd* g) {
            return obstacleCost(sp, field, o, 1.0, g);
          },
          "J_c");
    }
  }
  // A plane field too (gradient constant).
  const PlaneField floor(Vec3::UnitZ(), 0.0);
  o.safe_distance_m = 1.2;
  const UniformBspline s(randomAlong(rng, Vec3(0, 0, 1), Vec3(5, 0, 1), 10, 0.3), 0.0, 0.2);
  expectGradientMatches(
      s,
      [&](const UniformBspline& sp, Eigen::Matrix3Xd* g) {
        return obstacleCost(sp, floor, o, 1.0, g);
      },
      "J_c plane");
}

TEST(OptimCost, FeasibilityValueAndGradient) {
  CostOptions o;
  o.v_max_mps = 2.0;
  o.a_max_mps2 = 2.0;
  // Straight line at 3 m/s: 4 velocity control points with (3 - 2)^2 each, no acceleration.
  Eigen::Matrix3Xd q(3, 5);
  for (int i = 0; i < 5; ++i) q.col(i) = Vec3(0.3 * i, 0, 0);
  EXPECT_NEAR(feasibilityCost(q, 0.1, o, 1.0, nullptr), 4 * 1.0, 1e-9);
  // Constant acceleration 5 m/s^2 along y (and v below the limit): 3 points with (5 - 2)^2.
  for (int i = 0; i < 5; ++i) q.col(i) = Vec3(0, 0.5 * 5.0 * 0.01 * i * i, 0);
  EXPECT_NEAR(feasibilityCost(q, 0.1, o, 1.0, nullptr), 3 * 9.0, 1e-9);
  // Within limits: zero.
  EXPECT_EQ(feasibilityCost(q, 0.2, o, 1.0, nullptr), 0.0);
  Rng rng(13);
  for (int trial = 0; trial < 5; ++trial) {
    const double dt = 0.25;
    const UniformBspline s(randomAlong(rng, Vec3(0, 0, 1), Vec3(6, 0, 1), 15, 0.15), 0.0, dt);
    expectGradientMatches(
        s,
        [&](const UniformBspline& sp, Eigen::Matrix3Xd* g) {
          return feasibilityCost(sp.controlPoints(), sp.knotSpan(), o, 1.0, g);
        },
        "J_d");
  }
}

TEST(OptimCost, SwarmValueAndGradient) {
  CostOptions o;
  o.own_radius_m = 0.2;
  o.swarm_margin_m = 0.6;  // C = 1.0 against a 0.2 m peer
  o.ellipsoid_c = 4.0;
  o.swarm_samples_per_segment = 3;
  // Peer at rest 0.5 m above a hovering agent: ellipsoidal distance 0.5/sqrt(4) = 0.25,
  // d = -0.75, integrated over the 0.5 s span: 0.5625 * (num samples * h).
  {
    Eigen::Matrix3Xd own = Eigen::Matrix3Xd::Zero(3, 8);
    Eigen::Matrix3Xd peer_q = Eigen::Matrix3Xd::Zero(3, 4);
    peer_q.row(2).setConstant(0.5);
    const UniformBspline s(own, 0.0, 0.1);
    const std::vector<PeerTrajectory> peers{{UniformBspline(peer_q, -5.0, 0.1), 0.2, 1}};
    const double h = 0.1 / 3;
    const int num_samples = s.numSegments() * 3 + 1;
    EXPECT_NEAR(swarmCost(s, peers, o, 1.0, nullptr), num_samples * h * 0.75 * 0.75, 1e-12);
    // Peer at the same distance horizontally is 0.5 m away in the ellipsoidal metric.
    peer_q.row(2).setZero();
    peer_q.row(0).setConstant(0.5);
    const std::vector<PeerTrajectory> side{{UniformBspline(peer_q, -5.0, 0.1), 0.2, 1}};
    EXPECT_NEAR(swarmCost(s, side, o, 1.0, nullptr), num_samples * h * 0.25, 1e-12);
  }
  Rng rng(14);
  for (int trial = 0; trial < 5; ++trial) {
    // Own trajectory along +x, two peers: one head-on (in time), one crossing and ending early.
    const UniformBspline s(randomAlong(rng, Vec3(0, 0, 1), Vec3(4, 0, 1), 14, 0.3), 10.0, 0.25);
    std::vector<PeerTrajectory> peers;
    peers.push_back(
        {UniformBspline(randomAlong(rng, Vec3(4, 0.2, 1.2), Vec3(0, 0.1, 0.9), 12, 0.2), 10.2, 0.3),
         0.25, 1});
    peers.push_back(
        {UniformBspline(randomAlong(rng, Vec3(2, -2, 1), Vec3(2, 0.3, 1.3), 8, 0.1), 9.0, 0.3), 0.2,
         2});
    expectGradientMatches(
        s,
        [&](const UniformBspline& sp, Eigen::Matrix3Xd* g) {
          return swarmCost(sp, peers, o, 1.0, g);
        },
        "J_w");
    // The prepared sample grid gives the same value and gradient.
    const SwarmSamples grid = prepareSwarmSamples(s, peers, o);
    Eigen::Matrix3Xd g1 = Eigen::Matrix3Xd::Zero(3, s.numControlPoints());
    Eigen::Matrix3Xd g2 = g1;
    EXPECT_DOUBLE_EQ(swarmCost(s, peers, o, 1.0, &g1), swarmCost(s, grid, o, 1.0, &g2));
    EXPECT_EQ(g1, g2);
    UniformBspline stretched = s;
    stretched.stretchTime(1.1);
    EXPECT_FALSE(grid.matches(stretched));
    EXPECT_THROW(swarmCost(stretched, grid, o, 1.0, nullptr), UsageError);
  }
}

/// J_w and its gradient summed over every sample and every peer, with no pruning: the
/// definition (eq. 6-7) the pruned loop must reproduce.
double bruteForceSwarmCost(const UniformBspline& s, const std::vector<PeerTrajectory>& peers,
                           const CostOptions& o, Eigen::Matrix3Xd* grad) {
  const double ez = 1.0 / std::sqrt(o.ellipsoid_c);
  const double h = s.knotSpan() / o.swarm_samples_per_segment;
  const int num_samples = s.numSegments() * o.swarm_samples_per_segment + 1;
  double cost = 0.0;
  for (int j = 0; j < num_samples; ++j) {
    const double t = s.startTime() + j * h;
    double u = 0.0;
    const int seg = s.locate(t, &u);
    UniformBspline::Weights w;
    s.basisWeights(u, 0, &w);
    const Vec3 p = s.position(t);
    for (const PeerTrajectory& peer : peers) {
      const Vec3 diff = peer.traj.position(t) - p;
      const Vec3 r(diff.x(), diff.y(), ez * diff.z());
      const double d = r.norm() - o.swarmClearance(peer.radius_m);
      if (d >= 0.0) continue;
      cost += h * d * d;
      const Vec3 dd_dp = -Vec3(r.x(), r.y(), ez * r.z()) / r.norm();
      for (int m = 0; m < 4; ++m)
        grad->col(seg + m) += w[static_cast<size_t>(m)] * h * 2.0 * d * dd_dp;
    }
  }
  return cost;
}

TEST(OptimCost, SwarmCandidatesSkipOnlyPairsWithoutCost) {
  // A crowd: eight peers, some crossing the own trajectory, some far; the candidate list (built
  // once, reused while the control points move less than its margin) must give the value and
  // gradient of the unpruned sum after small moves, after moves just inside the margin aimed at
  // the peers, and after large moves (which rebuild it).
  CostOptions o;
  o.ellipsoid_c = 2.0;
  Rng rng(41);
  int with_cost = 0;
  int pruned = 0;
  for (int trial = 0; trial < 20; ++trial) {
    UniformBspline s(randomAlong(rng, Vec3(0, 0, 1), Vec3(4, 0, 1), 16, 0.3), 3.0, 0.25);
    std::vector<PeerTrajectory> peers;
    for (int k = 0; k < 8; ++k) {
      const Vec3 a(rng.uniform(-1, 5), rng.uniform(-3, 3), rng.uniform(0.5, 1.5));
      const Vec3 b(rng.uniform(-1, 5), rng.uniform(-3, 3), rng.uniform(0.5, 1.5));
      peers.push_back({UniformBspline(randomAlong(rng, a, b, 10, 0.2), rng.uniform(2.5, 3.5), 0.3),
                       0.2, k + 1});
    }
    const SwarmSamples grid = prepareSwarmSamples(s, peers, o);
    SwarmCandidates candidates;
    candidates.margin_m = 0.3;
    int expected_rebuilds = 0;
    for (int step = 0; step < 12; ++step) {
      Eigen::Matrix3Xd q = s.controlPoints();
      // Steps 0-3 tiny, 4-7 just inside the margin towards a peer, 8-11 large.
      const double size = step < 4 ? 0.01 : step < 8 ? 0.2 : 1.0;
      const bool rebuild = step == 0 || step >= 8;
      expected_rebuilds += rebuild ? 1 : 0;
      if (step > 0) {
        const Vec3 towards =
            (peers[static_cast<size_t>(step % 8)].traj.position(4.0) - s.position(4.0))
                .normalized();
        for (Eigen::Index i = 3; i < q.cols(); ++i) {
          // Within the margin: every point moves by at most size in the scaled metric.
          const Vec3 move = size < 1.0 ? Vec3(size / std::sqrt(2.0) * towards.x(),
                                              size / std::sqrt(2.0) * towards.y(), 0.0)
                                       : Vec3::Random() * size;
          q.col(i) = candidates.q_ref.cols() == q.cols() && !rebuild
                         ? Eigen::Vector3d(candidates.q_ref.col(i) + move)
                         : Eigen::Vector3d(q.col(i) + move);
        }
        s.setControlPoints(q);
      }
      Eigen::Matrix3Xd g_ref = Eigen::Matrix3Xd::Zero(3, q.cols());
      Eigen::Matrix3Xd g_plain = g_ref;
      Eigen::Matrix3Xd g_cand = g_ref;
      const double ref = bruteForceSwarmCost(s, peers, o, &g_ref);
      const double plain = swarmCost(s, grid, o, 1.0, &g_plain);
      const double cand = swarmCost(s, grid, o, 1.0, &g_cand, &candidates);
      EXPECT_EQ(plain, cand) << "trial " << trial << " step " << step;
      EXPECT_EQ(g_plain, g_cand) << "trial " << trial << " step " << step;
      EXPECT_NEAR(plain, ref, 1e-12 * (1.0 + ref)) << "trial " << trial << " step " << step;
      EXPECT_LT((g_plain - g_ref).norm(), 1e-10 * (1.0 + g_ref.norm()));
      EXPECT_EQ(candidates.rebuilds, expected_rebuilds) << "trial " << trial << " step " << step;
      with_cost += ref > 0.0 ? 1 : 0;
      const size_t all_pairs = (grid.run_begin.size() - 1) * peers.size();
      pruned += candidates.peers.size() < all_pairs ? 1 : 0;
    }
  }
  EXPECT_GT(with_cost, 100) << "too few steps with a peer closer than C: the test is vacuous";
  EXPECT_GT(pruned, 200) << "the candidate list never skipped a pair";
}

TEST(OptimCost, TerminalAndBoundsValueAndGradient) {
  Rng rng(15);
  const UniformBspline s(randomAlong(rng, Vec3(0, 0, 1), Vec3(4, 0, 1), 10, 0.3), 0.0, 0.25);
  const Vec3 goal(5, 1, 2);
  EXPECT_NEAR(terminalCost(s, goal, 1.0, nullptr), (s.position(s.endTime()) - goal).squaredNorm(),
              1e-12);
  expectGradientMatches(
      s,
      [&](const UniformBspline& sp, Eigen::Matrix3Xd* g) { return terminalCost(sp, goal, 1.0, g); },
      "J_t");
  CostOptions o;
  o.use_bounds = true;
  o.bounds_min_m = Vec3(-1, -0.1, 0.0);
  o.bounds_max_m = Vec3(3.5, 0.2, 1.3);
  o.bounds_margin_m = 0.1;
  expectGradientMatches(
      s,
      [&](const UniformBspline& sp, Eigen::Matrix3Xd* g) {
        return boundsCost(sp.controlPoints(), o, 1.0, g);
      },
      "J_b");
  o.use_bounds = false;
  EXPECT_EQ(boundsCost(s.controlPoints(), o, 1.0, nullptr), 0.0);
}

TEST(OptimCost, TotalCostGradientAndBreakdown) {
  const SpheresField field({{Vec3(2.0, 0.3, 1.0), 0.8}, {Vec3(4.0, -1.0, 1.0), 0.6}});
  CostOptions o;
  o.obstacle_samples_per_segment = 2;
  o.use_bounds = true;
  o.bounds_min_m = Vec3(-1, -0.4, 0.5);
  o.bounds_max_m = Vec3(10, 10, 3);
  Rng rng(16);
  std::vector<PeerTrajectory> peers{
      {UniformBspline(randomAlong(rng, Vec3(5, 0, 1.2), Vec3(0, 0.2, 1), 12, 0.2), 0.0, 0.3), 0.2,
       3}};
  const TrajectoryCost cost(o, &field, peers, Vec3(6, 0.5, 1));
  for (int trial = 0; trial < 5; ++trial) {
    const UniformBspline s(randomAlong(rng, Vec3(0, 0, 1), Vec3(5, 0, 1), 18, 0.3), 0.0, 0.15);
    CostBreakdown b;
    Eigen::Matrix3Xd g;
    const double total = cost.evaluate(s, &g, &b);
    EXPECT_GT(b.smooth, 0.0);
    EXPECT_GT(b.obstacle, 0.0);
    EXPECT_GT(b.feasibility, 0.0);
    EXPECT_GT(b.swarm, 0.0);
    EXPECT_GT(b.terminal, 0.0);
    EXPECT_GT(b.bounds, 0.0);
    EXPECT_NEAR(total, b.smooth + b.obstacle + b.feasibility + b.swarm + b.terminal + b.bounds,
                1e-9 * total);
    EXPECT_NEAR(b.obstacle, o.lambda_obstacle * obstacleCost(s, field, o, 1.0, nullptr), 1e-9);
    expectGradientMatches(
        s,
        [&](const UniformBspline& sp, Eigen::Matrix3Xd* grad) {
          if (grad == nullptr) return cost.evaluate(sp, nullptr);
          Eigen::Matrix3Xd gg;
          const double v = cost.evaluate(sp, &gg);
          *grad += gg;
          return v;
        },
        "J total");
  }
}

TEST(OptimCost, GradientShapeMisuseThrows) {
  Eigen::Matrix3Xd q = Eigen::Matrix3Xd::Zero(3, 6);
  Eigen::Matrix3Xd wrong = Eigen::Matrix3Xd::Zero(3, 5);
  EXPECT_THROW(smoothnessCost(q, 1.0, &wrong), UsageError);
}

}  // namespace
}  // namespace swarmplan::optim
