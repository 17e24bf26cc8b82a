// Uniform B-spline trajectory in absolute time (EGO-Planner / Fast-Planner style back end).
//
// A spline of degree p with control points q_0..q_N (N+1 of them) and knot span dt has the
// knots t_j = t0 + (j - p)·dt, j = 0..N+p+1, and is valid on [t0, t0 + (N+1-p)·dt]. Segment s
// (s = 0..N-p) covers [t0 + s·dt, t0 + (s+1)·dt] and is a combination of q_s..q_{s+p}:
//   p(t) = [1 u u^2 .. u^p] · M · [q_s .. q_{s+p}]^T,  u = (t - t0)/dt - s in [0, 1],
// with M the (p+1)x(p+1) uniform basis matrix (Qin 2000). Degrees 0..5 are supported; the
// planner uses degree 3.
//
// Time clamping: every evaluation (position, velocity, ...) at t < startTime() is evaluated at
// startTime(), and at t > endTime() at endTime(). So a velocity queried after the end is the end
// velocity (zero for a trajectory that ends at rest), not an extrapolation.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "swarmplan/common/polyline.h"
#include "swarmplan/common/types.h"

namespace swarmplan::traj {

/// Position, velocity and acceleration at one instant (boundary conditions of a fit).
struct KinematicState {
  Vec3 pos_m = Vec3::Zero();
  Vec3 vel_mps = Vec3::Zero();
  Vec3 acc_mps2 = Vec3::Zero();
};

class UniformBspline {
 public:
  static constexpr int kMaxDegree = 5;
  /// Basis weights of the p+1 control points that influence one instant.
  using Weights = std::array<double, kMaxDegree + 1>;

  /// An empty spline (no control points); only empty(), degree() and assignment are usable.
  UniformBspline() = default;
  /// Throws UsageError unless 0 <= degree <= 5, dt_s > 0 and finite, control points >= degree+1.
  UniformBspline(Eigen::Matrix3Xd control_points, double t0_s, double dt_s, int degree = 3);
  UniformBspline(const std::vector<Vec3>& control_points, double t0_s, double dt_s, int degree = 3);

  [[nodiscard]] bool empty() const { return q_.cols() == 0; }
  [[nodiscard]] int degree() const { return degree_; }
  [[nodiscard]] double startTime() const { return t0_; }
  [[nodiscard]] double endTime() const { return t0_ + numSegments() * dt_; }
  [[nodiscard]] double duration() const { return numSegments() * dt_; }
  /// Knot span dt in seconds.
  [[nodiscard]] double knotSpan() const { return dt_; }
  [[nodiscard]] int numControlPoints() const { return static_cast<int>(q_.cols()); }
  /// Number of polynomial segments N+1-p.
  [[nodiscard]] int numSegments() const { return empty() ? 0 : numControlPoints() - degree_; }

  [[nodiscard]] const Eigen::Matrix3Xd& controlPoints() const { return q_; }
  [[nodiscard]] Vec3 controlPoint(int i) const { return q_.col(i); }
  [[nodiscard]] std::vector<Vec3> controlPointVector() const;
  /// Time from which the spline stays at rest: the start of the first segment whose control
  /// points, and all after them, are equal (endTime() when none is).
  [[nodiscard]] double restTime() const;
  /// Replaces the control points (any count >= degree+1); reuses storage when the count is equal.
  void setControlPoints(const Eigen::Matrix3Xd& control_points);
  /// Shifts the start time t0 (the knot span is unchanged).
  void setStartTime(double t0_s) { t0_ = t0_s; }

  /// Evaluation at absolute time t (clamped to [startTime(), endTime()], see file comment).
  [[nodiscard]] Vec3 position(double t) const { return evaluate(t, 0); }
  [[nodiscard]] Vec3 velocity(double t) const { return evaluate(t, 1); }
  [[nodiscard]] Vec3 acceleration(double t) const { return evaluate(t, 2); }
  [[nodiscard]] Vec3 jerk(double t) const { return evaluate(t, 3); }
  /// order-th time derivative at t (order >= 0; zero for order > degree).
  [[nodiscard]] Vec3 evaluate(double t, int order) const;

  /// velocity(t) and acceleration(t) with one segment look-up (the same values, bit for bit).
  void velocityAndAcceleration(double t, Vec3* velocity, Vec3* acceleration) const;

  /// Locates t (clamped): returns the segment s (its first control point is q_s) and sets *u.
  int locate(double t, double* u) const;
  /// Weights w[0..p] of q_s..q_{s+p} for the order-th time derivative at local parameter u:
  /// d^order p / dt^order = sum_j w[j] q_{s+j}. Includes the 1/dt^order factor.
  void basisWeights(double u, int order, Weights* w) const;

  /// The degree p-1 spline of the derivative: control points (q[i+1]-q[i])/dt, same t0 and dt,
  /// same valid interval. Throws UsageError for degree 0.
  [[nodiscard]] UniformBspline derivative() const;
  /// dt *= factor (factor > 0); t0 stays. Velocities scale by 1/factor, accelerations 1/factor^2.
  void stretchTime(double factor);

  /// Convex-hull upper bounds: max norm of the velocity / acceleration control points.
  /// ||v(t)|| <= maxVelocity() for all t because v(t) is a convex combination of them.
  [[nodiscard]] double maxVelocity() const;
  [[nodiscard]] double maxAcceleration() const;
  /// Maxima of ||v(t)|| / ||a(t)|| sampled every step_s (and at the end time).
  [[nodiscard]] double maxVelocitySampled(double step_s = 0.01) const;
  [[nodiscard]] double maxAccelerationSampled(double step_s = 0.01) const;

  /// Least-squares fit of a spline whose knot times are t0_s + k·dt_s to samples[k] taken at those
  /// times (k = 0..K-1, K >= 2, degree 3 only), so the spline has K+2 control points and K-1
  /// segments. The boundary states are HARD equality constraints (solved by the KKT system of
  /// the equality-constrained least-squares problem, per axis); the samples are soft.
  /// Requires K + 2 >= 6 control points, i.e. K >= 4. Throws UsageError otherwise.
  static UniformBspline fit(const std::vector<Vec3>& samples, double t0_s, double dt_s,
                            const KinematicState& start, const KinematicState& end);

 private:
  /// The order-th derivative in segment s at local parameter u: sum_j w[j] q_{s+j}.
  [[nodiscard]] Vec3 combine(int s, double u, int order) const;
  [[nodiscard]] double maxDerivativeNorm(int order) const;
  [[nodiscard]] double maxSampledNorm(int order, double step_s) const;
  void computeBasisMatrix();
  void computeInverseDtPowers();

  int degree_ = 3;
  double t0_ = 0.0;
  double dt_ = 1.0;
  Eigen::Matrix3Xd q_;
  /// m_(i, j): coefficient of u^i in the basis function of q_{s+j}.
  Eigen::Matrix<double, kMaxDegree + 1, kMaxDegree + 1> m_ =
      Eigen::Matrix<double, kMaxDegree + 1, kMaxDegree + 1>::Zero();
  /// inv_dt_pow_[r] = dt^-r (kept in sync with dt_).
  std::array<double, kMaxDegree + 1> inv_dt_pow_{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
};

/// Options of pathToBspline.
struct PathFitOptions {
  /// Nominal cruise speed used to time the path.
  double nominal_speed_mps = 1.5;
  /// Acceleration of the trapezoidal speed profile that times the path (start and stop).
  double nominal_acceleration_mps2 = 1.0;
  /// Target spacing of samples (and so of control points) along the path.
  double control_point_spacing_m = 0.35;
  /// When > 0, the knot span dt exactly (replaces control_point_spacing_m / nominal_speed_mps),
  /// so every trajectory of one agent shares its knot grid.
  double knot_span_s = 0.0;
};

/// Initial spline from a front-end polyline: times the path with a trapezoidal speed profile
/// (from the start speed along the path, accelerate at nominal_acceleration to nominal_speed,
/// cruise, brake to rest at the end), samples it at uniform times dt ~= control_point_spacing /
/// nominal_speed (so cruising samples are control_point_spacing apart by arc length; at least 4
/// samples, the last exactly at path.back()), and fits them (UniformBspline::fit) with `start` as
/// start state (start.pos_m replaces path.front()) and rest at path.back().
/// Throws UsageError for an empty path, non-positive options or non-finite points.
UniformBspline pathToBspline(const Path& path, const KinematicState& start, double t0_s,
                             const PathFitOptions& options = {});

}  // namespace swarmplan::traj
