// The smoothness preconditioner of the back end's L-BFGS solve (OptimizerOptions::
// smoothness_preconditioner_mu). J_s (paper eq. 5, the squared third differences of the control
// points) is badly conditioned: moving a stretch of trajectory sideways costs J_s almost nothing,
// while the penalties (J_w, J_c, J_d) act on single control points, so plain gradient steps put
// kinks at the points a penalty touches and L-BFGS needs hundreds of evaluations to turn them
// into a smooth detour. The solve instead works on y = L^T x, where L L^T = A is J_s's Hessian
// on the decision variables plus mu I: a gradient step in y is the step A^{-1} g in x, a smooth
// deformation of the whole free trajectory (the metric of CHOMP's covariant gradient descent).
// The minimizer is the same; only the path to it changes.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace swarmplan::optim {

class SmoothnessPreconditioner {
 public:
  /// A spline of n control points whose first `fixed` are held, followed by `vars` decision
  /// columns; with tie_end the last decision column moves the last three control points
  /// together (n == fixed + vars + 2), otherwise the columns after the decision ones are held
  /// too (a fixed end). mu > 0 regularizes A (the far end of a spline held only at its start is
  /// nearly free in J_s).
  SmoothnessPreconditioner(int n, int fixed, int vars, bool tie_end, double mu);

  /// A = P^T D3^T D3 P + mu I (P: decision columns -> control points, D3: third differences):
  /// half J_s's Hessian (J_s = sum ||D3 q||^2 at λs = 1) plus mu I.
  [[nodiscard]] const Eigen::MatrixXd& hessian() const { return a_; }
  /// False when A could not be factored (then the solve runs unpreconditioned).
  [[nodiscard]] bool ok() const { return ok_; }

  /// In-place maps of 3 x vars column-major decision vectors (x: control points, y: the solve's).
  void toSolveSpace(double* x_to_y) const;                ///< y = L^T x
  void toControlSpace(const double* y, double* x) const;  ///< x = L^{-T} y
  void toSolveGradient(double* gx_to_gy) const;           ///< g_y = L^{-1} g_x

 private:
  Eigen::Index vars_;
  Eigen::MatrixXd a_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  bool ok_ = false;
  mutable Eigen::MatrixXd work_;  ///< vars x 3
};

}  // namespace swarmplan::optim
