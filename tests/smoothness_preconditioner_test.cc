#include "swarmplan/optim/smoothness_preconditioner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "swarmplan/common/check.h"
#include "swarmplan/common/rng.h"
#include "swarmplan/optim/bspline_optimizer.h"
#include "swarmplan/optim/cost_terms.h"
#include "swarmplan/optim/trajectory_checks.h"

namespace swarmplan::optim {
namespace {

using traj::KinematicState;
using traj::PeerTrajectory;
using traj::UniformBspline;

/// n control points, `fixed` held, the decision columns after them (the last one moving the last
/// three together with tie_end), as the optimizer packs them.
struct Layout {
  int n, fixed, vars;
  bool tie_end;
  [[nodiscard]] Eigen::Matrix3Xd unpack(const Eigen::Matrix3Xd& held,
                                        const std::vector<double>& x) const {
    Eigen::Matrix3Xd q = held;
    for (int v = 0; v < vars; ++v) {
      for (int a = 0; a < 3; ++a) q(a, fixed + v) = x[static_cast<std::size_t>(3 * v + a)];
    }
    if (tie_end) {
      q.col(n - 2) = q.col(n - 3);
      q.col(n - 1) = q.col(n - 3);
    }
    return q;
  }
  [[nodiscard]] std::vector<double> pack(const Eigen::Matrix3Xd& grad) const {
    std::vector<double> g(static_cast<std::size_t>(3 * vars));
    for (int v = 0; v < vars; ++v) {
      for (int a = 0; a < 3; ++a) g[static_cast<std::size_t>(3 * v + a)] = grad(a, fixed + v);
    }
    if (tie_end) {
      for (int a = 0; a < 3; ++a) {
        g[static_cast<std::size_t>(3 * (vars - 1) + a)] += grad(a, n - 2) + grad(a, n - 1);
      }
    }
    return g;
  }
};

std::vector<double> randomVector(Rng& rng, std::size_t n) {
  std::vector<double> v(n);
  for (double& x : v) x = rng.uniform(-2.0, 2.0);
  return v;
}

/// J_s on the decision vector, its gradient packed.
double smoothness(const Layout& l, const Eigen::Matrix3Xd& held, const std::vector<double>& x,
                  std::vector<double>* g) {
  Eigen::Matrix3Xd grad = Eigen::Matrix3Xd::Zero(3, l.n);
  const double f = smoothnessCost(l.unpack(held, x), 1.0, &grad);
  if (g != nullptr) *g = l.pack(grad);
  return f;
}

class PreconditionerLayouts : public ::testing::TestWithParam<bool> {};

TEST_P(PreconditionerLayouts, HessianIsHalfJsHessianPlusMu) {
  const bool tie = GetParam();
  const Layout l{12, 3, tie ? 7 : 9, tie};
  Rng rng(3);
  Eigen::Matrix3Xd held = Eigen::Matrix3Xd::Random(3, l.n);
  const double mu = 0.01;
  const SmoothnessPreconditioner p(l.n, l.fixed, l.vars, l.tie_end, mu);
  ASSERT_TRUE(p.ok());
  // J_s is quadratic: central differences of its gradient give the Hessian exactly (up to
  // rounding), in x, y and z alike.
  const std::vector<double> x = randomVector(rng, static_cast<std::size_t>(3 * l.vars));
  const double h = 1e-4;
  for (int a = 0; a < 3; ++a) {
    for (int j = 0; j < l.vars; ++j) {
      std::vector<double> xp = x, xm = x, gp, gm;
      xp[static_cast<std::size_t>(3 * j + a)] += h;
      xm[static_cast<std::size_t>(3 * j + a)] -= h;
      smoothness(l, held, xp, &gp);
      smoothness(l, held, xm, &gm);
      for (int i = 0; i < l.vars; ++i) {
        const double numeric = (gp[static_cast<std::size_t>(3 * i + a)] -
                                gm[static_cast<std::size_t>(3 * i + a)]) / (2 * h);
        EXPECT_NEAR(2.0 * (p.hessian()(i, j) - (i == j ? mu : 0.0)), numeric, 1e-6)
            << "axis " << a << " entry " << i << "," << j;
      }
    }
  }
}

TEST_P(PreconditionerLayouts, MapsAreInverseAndTheGradientIsTheChainRule) {
  const bool tie = GetParam();
  const Layout l{15, 3, tie ? 10 : 12, tie};
  Rng rng(5);
  const Eigen::Matrix3Xd held = Eigen::Matrix3Xd::Random(3, l.n);
  const SmoothnessPreconditioner p(l.n, l.fixed, l.vars, l.tie_end, 0.01);
  const auto dim = static_cast<std::size_t>(3 * l.vars);
  const std::vector<double> x = randomVector(rng, dim);
  std::vector<double> y = x, back(dim);
  p.toSolveSpace(y.data());
  p.toControlSpace(y.data(), back.data());
  for (std::size_t i = 0; i < dim; ++i) EXPECT_NEAR(back[i], x[i], 1e-9);
  // f(x) = J_s + sum sin(x_i), not quadratic: g_y = L^{-1} g_x against central differences of
  // y -> f(L^{-T} y).
  const auto f = [&](const std::vector<double>& xv, std::vector<double>* g) {
    double v = smoothness(l, held, xv, g);
    for (std::size_t i = 0; i < dim; ++i) {
      v += std::sin(xv[i]);
      if (g != nullptr) (*g)[i] += std::cos(xv[i]);
    }
    return v;
  };
  std::vector<double> g;
  f(x, &g);
  p.toSolveGradient(g.data());
  const double h = 1e-6;
  for (std::size_t i = 0; i < dim; ++i) {
    std::vector<double> yp = y, ym = y, xp(dim), xm(dim);
    yp[i] += h;
    ym[i] -= h;
    p.toControlSpace(yp.data(), xp.data());
    p.toControlSpace(ym.data(), xm.data());
    const double numeric = (f(xp, nullptr) - f(xm, nullptr)) / (2 * h);
    EXPECT_NEAR(g[i], numeric, 1e-5 * std::max(1.0, std::abs(numeric))) << "component " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(TieEnd, PreconditionerLayouts, ::testing::Bool());

TEST(SmoothnessPreconditioner, RejectsABadLayoutOrMu) {
  EXPECT_THROW(SmoothnessPreconditioner(10, 3, 7, true, 0.01), UsageError);  // 3 + 7 + 2 != 10
  EXPECT_THROW(SmoothnessPreconditioner(10, 3, 5, true, 0.0), UsageError);
  EXPECT_NO_THROW(SmoothnessPreconditioner(10, 3, 7, false, 0.01));
  EXPECT_NO_THROW(SmoothnessPreconditioner(10, 3, 4, false, 0.01));  // the end held (end_fixed)
}

UniformBspline straightLine(const Vec3& from, const Vec3& to, double t0, double speed) {
  traj::PathFitOptions fit;
  fit.nominal_speed_mps = speed;
  return traj::pathToBspline({from, to}, KinematicState{from, Vec3::Zero(), Vec3::Zero()}, t0, fit);
}

// What it is for: a crowd. Three peers cross the drone's straight way at once (head on, and from
// either side); within 60 evaluations the preconditioned solve keeps 0.9 m from them (J_w's C is
// 1.0 m), the plain one does not (measured: 0.56 m, and 0.65 m after 150).
TEST(SmoothnessPreconditioner, ClearsCrossingPeersWithinABudgetThePlainSolveDoesNot) {
  const Vec3 start(0, 0, 1), goal(8, 0, 1);
  const UniformBspline initial = straightLine(start, goal, 0.0, 1.5);
  const std::vector<PeerTrajectory> peers{
      {straightLine(Vec3(8, 0.1, 1), Vec3(0, 0.1, 1), 0.0, 1.5), 0.2, 1},
      {straightLine(Vec3(4, -4, 1), Vec3(4, 4, 1), 0.0, 1.5), 0.2, 2},
      {straightLine(Vec3(4.6, 4, 1), Vec3(4.6, -4, 1), 0.0, 1.5), 0.2, 3}};
  OptimizerOptions opt;
  opt.cost.own_radius_m = 0.2;
  opt.cost.v_max_mps = 2.0;
  opt.cost.a_max_mps2 = 2.0;
  opt.max_evaluations = 60;
  opt.max_time_reallocations = 0;
  const auto separation = [&](const UniformBspline& s) {
    return checkSeparation(s, peers, 0.2, 0.5, 0.0, opt.cost.ellipsoid_c, 0.0, 0.01);
  };
  ASSERT_FALSE(separation(initial).ok);
  opt.smoothness_preconditioner_mu = 0.0;
  const OptimizeResult plain = BsplineOptimizer(opt).optimize(initial, nullptr, peers, goal);
  opt.smoothness_preconditioner_mu = 0.01;
  const OptimizeResult pre = BsplineOptimizer(opt).optimize(initial, nullptr, peers, goal);
  EXPECT_FALSE(separation(plain.spline).ok) << "the plain solve cleared them: the test is vacuous";
  const SeparationReport s = separation(pre.spline);
  EXPECT_TRUE(s.ok) << "min distance " << s.min_distance_m << " at t " << s.time_s;
  EXPECT_LT(pre.cost.total, plain.cost.total);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(pre.spline.controlPoint(i), initial.controlPoint(i));
}

}  // namespace
}  // namespace swarmplan::optim
