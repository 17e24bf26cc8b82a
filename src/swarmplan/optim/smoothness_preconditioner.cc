#include "swarmplan/optim/smoothness_preconditioner.h"

#include <array>

#include "swarmplan/common/check.h"

namespace swarmplan::optim {

SmoothnessPreconditioner::SmoothnessPreconditioner(int n, int fixed, int vars, bool tie_end,
                                                   double mu)
    : vars_(vars) {
  SP_CHECK(vars > 0 && fixed >= 0 && (tie_end ? n == fixed + vars + 2 : n >= fixed + vars),
           "preconditioner: {} control points, {} fixed, {} decision columns, tie_end {}", n, fixed,
           vars, tie_end);
  SP_CHECK(mu > 0.0, "preconditioner: mu = {} must be > 0", mu);
  // Decision column of control point `col` (-1: fixed).
  const auto var_of = [&](int col) {
    if (col < fixed) return -1;
    if (tie_end && col >= n - 3) return vars - 1;
    return col - fixed < vars ? col - fixed : -1;
  };
  a_ = mu * Eigen::MatrixXd::Identity(vars, vars);
  constexpr std::array<double, 4> kThirdDifference{-1.0, 3.0, -3.0, 1.0};
  for (int i = 0; i + 3 < n; ++i) {
    // One row of D3 P: the coefficients of q_i..q_{i+3} summed per decision column.
    std::array<int, 4> idx{};
    std::array<double, 4> coef{};
    int m = 0;
    for (int k = 0; k < 4; ++k) {
      const int v = var_of(i + k);
      if (v < 0) continue;
      int j = 0;
      while (j < m && idx[static_cast<std::size_t>(j)] != v) ++j;
      if (j == m) {
        idx[static_cast<std::size_t>(m)] = v;
        ++m;
      }
      coef[static_cast<std::size_t>(j)] += kThirdDifference[static_cast<std::size_t>(k)];
    }
    for (int p = 0; p < m; ++p) {
      for (int q = 0; q < m; ++q) {
        a_(idx[static_cast<std::size_t>(p)], idx[static_cast<std::size_t>(q)]) +=
            coef[static_cast<std::size_t>(p)] * coef[static_cast<std::size_t>(q)];
      }
    }
  }
  llt_.compute(a_);
  ok_ = llt_.info() == Eigen::Success;
}

void SmoothnessPreconditioner::toSolveSpace(double* v) const {
  Eigen::Map<Eigen::Matrix3Xd> m(v, 3, vars_);
  work_ = llt_.matrixU() * m.transpose();
  m = work_.transpose();
}

void SmoothnessPreconditioner::toControlSpace(const double* y, double* x) const {
  work_ = Eigen::Map<const Eigen::Matrix3Xd>(y, 3, vars_).transpose();
  llt_.matrixU().solveInPlace(work_);
  Eigen::Map<Eigen::Matrix3Xd>(x, 3, vars_) = work_.transpose();
}

void SmoothnessPreconditioner::toSolveGradient(double* g) const {
  Eigen::Map<Eigen::Matrix3Xd> m(g, 3, vars_);
  work_ = m.transpose();
  llt_.matrixL().solveInPlace(work_);
  m = work_.transpose();
}

}  // namespace swarmplan::optim
