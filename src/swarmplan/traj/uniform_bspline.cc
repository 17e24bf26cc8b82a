#include "swarmplan/traj/uniform_bspline.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "swarmplan/common/check.h"

namespace swarmplan::traj {
namespace {

double binomial(int n, int k) {
  if (k < 0 || k > n) return 0.0;
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

double factorial(int n) {
  double r = 1.0;
  for (int i = 2; i <= n; ++i) r *= i;
  return r;
}

}  // namespace

UniformBspline::UniformBspline(Eigen::Matrix3Xd control_points, double t0_s, double dt_s,
                               int degree)
    : degree_(degree), t0_(t0_s), dt_(dt_s), q_(std::move(control_points)) {
  SP_CHECK(degree >= 0 && degree <= kMaxDegree, "degree {} not in [0, {}]", degree, kMaxDegree);
  SP_CHECK(std::isfinite(dt_s) && dt_s > 0.0, "knot span dt_s = {} must be positive", dt_s);
  SP_CHECK(std::isfinite(t0_s), "start time t0_s = {} must be finite", t0_s);
  SP_CHECK(q_.cols() >= degree + 1, "{} control points given, degree {} needs at least {}",
           q_.cols(), degree, degree + 1);
  computeBasisMatrix();
  computeInverseDtPowers();
}

void UniformBspline::computeInverseDtPowers() {
  inv_dt_pow_[0] = 1.0;
  for (int r = 1; r <= kMaxDegree; ++r)
    inv_dt_pow_[static_cast<size_t>(r)] = inv_dt_pow_[static_cast<size_t>(r - 1)] / dt_;
}

UniformBspline::UniformBspline(const std::vector<Vec3>& control_points, double t0_s, double dt_s,
                               int degree)
    : UniformBspline(
          [&] {
            Eigen::Matrix3Xd q(3, static_cast<Eigen::Index>(control_points.size()));
            for (size_t i = 0; i < control_points.size(); ++i) q.col(i) = control_points[i];
            return q;
          }(),
          t0_s, dt_s, degree) {}

void UniformBspline::computeBasisMatrix() {
  // Qin (2000), "General matrix representations for B-splines", with order k = p + 1:
  // m_(i,j) = C(k-1, i) / (k-1)! * sum_{s=j}^{k-1} (-1)^(s-j) C(k, s-j) (k-s-1)^(k-1-i).
  const int k = degree_ + 1;
  m_.setZero();
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      double sum = 0.0;
      for (int s = j; s < k; ++s) {
        const double sign = ((s - j) % 2 == 0) ? 1.0 : -1.0;
        sum += sign * binomial(k, s - j) * std::pow(static_cast<double>(k - s - 1), k - 1 - i);
      }
      m_(i, j) = binomial(k - 1, i) / factorial(k - 1) * sum;
    }
  }
}

std::vector<Vec3> UniformBspline::controlPointVector() const {
  std::vector<Vec3> out(static_cast<size_t>(q_.cols()));
  for (Eigen::Index i = 0; i < q_.cols(); ++i) out[static_cast<size_t>(i)] = q_.col(i);
  return out;
}

double UniformBspline::restTime() const {
  int first = numControlPoints() - 1;
  while (first > 0 && (q_.col(first - 1) - q_.col(first)).norm() < 1e-9) --first;
  return std::min(endTime(), t0_ + first * dt_);
}

void UniformBspline::setControlPoints(const Eigen::Matrix3Xd& control_points) {
  SP_CHECK(control_points.cols() >= degree_ + 1,
           "{} control points given, degree {} needs at least {}", control_points.cols(), degree_,
           degree_ + 1);
  if (control_points.cols() == q_.cols()) {
    q_.noalias() = control_points;
  } else {
    q_ = control_points;
  }
}

int UniformBspline::locate(double t, double* u) const {
  SP_CHECK(!empty(), "evaluating an empty spline");
  const int last = numSegments() - 1;
  double x = (t - t0_) / dt_;
  if (!(x > 0.0)) x = 0.0;  // also maps NaN to the start
  int s = static_cast<int>(std::min(std::floor(x), static_cast<double>(last)));
  double local = x - s;
  if (local > 1.0) local = 1.0;
  *u = local;
  return s;
}

namespace {

/// The weights of the r-th derivative of the k = p + 1 basis functions at u (w[j] for q_{s+j},
/// times `scale` = dt^-r; the entries from k on are 0): d^r/du^r of u^i is i!/(i-r)! u^(i-r).
/// Inlined with constant k and r (fixedBasisWeights) the compiler unrolls it: the same
/// operations in the same order, so the same bits, for the cubics evaluated millions of times
/// per flight.
[[gnu::always_inline]] inline void weightsLoop(const Eigen::Matrix<double, 6, 6>& m, double u,
                                               int k, int r, double scale,
                                               UniformBspline::Weights* w) {
  std::array<double, UniformBspline::kMaxDegree + 1> powers{};
  double p = 1.0;
  for (int i = r; i < k; ++i) {
    double c = 1.0;
    for (int f = i - r + 1; f <= i; ++f) c *= f;
    powers[static_cast<size_t>(i)] = c * p;
    p *= u;
  }
  for (int j = 0; j < k; ++j) {
    double acc = 0.0;
    for (int i = r; i < k; ++i) acc += powers[static_cast<size_t>(i)] * m(i, j);
    (*w)[static_cast<size_t>(j)] = acc * scale;
  }
  for (auto j = static_cast<size_t>(k); j < w->size(); ++j) (*w)[j] = 0.0;
}

template <int K, int R>
void fixedBasisWeights(const Eigen::Matrix<double, 6, 6>& m, double u, double scale,
                       UniformBspline::Weights* w) {
  weightsLoop(m, u, K, R, scale, w);
}

}  // namespace

void UniformBspline::basisWeights(double u, int order, Weights* w) const {
  SP_CHECK(order >= 0, "derivative order {} must be >= 0", order);
  if (order > degree_) {
    w->fill(0.0);
    return;
  }
  const double scale = inv_dt_pow_[static_cast<size_t>(order)];
  if (degree_ == 3) {
    switch (order) {
      case 0:
        return fixedBasisWeights<4, 0>(m_, u, scale, w);
      case 1:
        return fixedBasisWeights<4, 1>(m_, u, scale, w);
      case 2:
        return fixedBasisWeights<4, 2>(m_, u, scale, w);
      default:
        return fixedBasisWeights<4, 3>(m_, u, scale, w);
    }
  }
  weightsLoop(m_, u, degree_ + 1, order, scale, w);
}

Vec3 UniformBspline::combine(int s, double u, int order) const {
  if (order > degree_) return Vec3::Zero();
  Weights w;
  basisWeights(u, order, &w);
  Vec3 r = Vec3::Zero();
  for (int j = 0; j <= degree_; ++j) r += w[static_cast<size_t>(j)] * q_.col(s + j);
  return r;
}

Vec3 UniformBspline::evaluate(double t, int order) const {
  SP_CHECK(order >= 0, "derivative order {} must be >= 0", order);
  double u = 0.0;
  const int s = locate(t, &u);
  return combine(s, u, order);
}

void UniformBspline::velocityAndAcceleration(double t, Vec3* velocity, Vec3* acceleration) const {
  double u = 0.0;
  const int s = locate(t, &u);
  *velocity = combine(s, u, 1);
  *acceleration = combine(s, u, 2);
}

UniformBspline UniformBspline::derivative() const {
  SP_CHECK(!empty(), "derivative of an empty spline");
  SP_CHECK(degree_ >= 1, "derivative of a degree-0 spline is not a spline");
  const Eigen::Index n = q_.cols();
  Eigen::Matrix3Xd d = (q_.rightCols(n - 1) - q_.leftCols(n - 1)) / dt_;
  return UniformBspline(std::move(d), t0_, dt_, degree_ - 1);
}

void UniformBspline::stretchTime(double factor) {
  SP_CHECK(std::isfinite(factor) && factor > 0.0, "stretch factor {} must be positive", factor);
  dt_ *= factor;
  computeInverseDtPowers();
}

double UniformBspline::maxDerivativeNorm(int order) const {
  SP_CHECK(!empty(), "empty spline");
  if (order > degree_) return 0.0;
  Eigen::Matrix3Xd d = q_;
  for (int r = 0; r < order; ++r) {
    const Eigen::Index n = d.cols();
    d = ((d.rightCols(n - 1) - d.leftCols(n - 1)) / dt_).eval();
  }
  return d.colwise().norm().maxCoeff();
}

double UniformBspline::maxSampledNorm(int order, double step_s) const {
  SP_CHECK(std::isfinite(step_s) && step_s > 0.0, "sampling step {} must be positive", step_s);
  double best = evaluate(endTime(), order).norm();
  const int count = static_cast<int>(std::ceil(duration() / step_s));
  for (int i = 0; i < count; ++i) best = std::max(best, evaluate(t0_ + i * step_s, order).norm());
  return best;
}

double UniformBspline::maxVelocity() const { return maxDerivativeNorm(1); }
double UniformBspline::maxAcceleration() const { return maxDerivativeNorm(2); }
double UniformBspline::maxVelocitySampled(double step_s) const { return maxSampledNorm(1, step_s); }
double UniformBspline::maxAccelerationSampled(double step_s) const {
  return maxSampledNorm(2, step_s);
}

UniformBspline UniformBspline::fit(const std::vector<Vec3>& samples, double t0_s, double dt_s,
                                   const KinematicState& start, const KinematicState& end) {
  constexpr int kDegree = 3;
  const int num_samples = static_cast<int>(samples.size());
  SP_CHECK(num_samples >= 4, "fit needs at least 4 samples, got {}", num_samples);
  const int n = num_samples + kDegree - 1;  // control points
  // A helper spline only for its basis weights.
  UniformBspline basis(Eigen::Matrix3Xd::Zero(3, n), t0_s, dt_s, kDegree);

  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(num_samples, n);
  Eigen::MatrixXd b(num_samples, 3);
  Weights w;
  for (int k = 0; k < num_samples; ++k) {
    SP_CHECK(samples[static_cast<size_t>(k)].allFinite(), "sample {} is not finite", k);
    double u = 0.0;
    const int s = basis.locate(t0_s + k * dt_s, &u);
    basis.basisWeights(u, 0, &w);
    for (int j = 0; j <= kDegree; ++j) a(k, s + j) += w[static_cast<size_t>(j)];
    b.row(k) = samples[static_cast<size_t>(k)].transpose();
  }
  // Equality constraints C q = d: start p, v, a at u = 0 of segment 0; end p, v, a at u = 1 of
  // the last segment.
  constexpr int kNumConstraints = 6;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(kNumConstraints, n);
  Eigen::MatrixXd d(kNumConstraints, 3);
  const Vec3 start_rows[3] = {start.pos_m, start.vel_mps, start.acc_mps2};
  const Vec3 end_rows[3] = {end.pos_m, end.vel_mps, end.acc_mps2};
  const int last_segment = n - kDegree - 1;
  for (int order = 0; order < 3; ++order) {
    SP_CHECK(start_rows[order].allFinite() && end_rows[order].allFinite(),
             "boundary state (derivative order {}) is not finite", order);
    basis.basisWeights(0.0, order, &w);
    for (int j = 0; j <= kDegree; ++j) c(order, j) = w[static_cast<size_t>(j)];
    d.row(order) = start_rows[order].transpose();
    basis.basisWeights(1.0, order, &w);
    for (int j = 0; j <= kDegree; ++j) c(3 + order, last_segment + j) = w[static_cast<size_t>(j)];
    d.row(3 + order) = end_rows[order].transpose();
  }
  // KKT system of min ||A q - b||^2 s.t. C q = d.
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + kNumConstraints, n + kNumConstraints);
  kkt.topLeftCorner(n, n) = 2.0 * a.transpose() * a;
  kkt.topRightCorner(n, kNumConstraints) = c.transpose();
  kkt.bottomLeftCorner(kNumConstraints, n) = c;
  Eigen::MatrixXd rhs(n + kNumConstraints, 3);
  rhs.topRows(n) = 2.0 * a.transpose() * b;
  rhs.bottomRows(kNumConstraints) = d;
  const Eigen::MatrixXd sol = kkt.partialPivLu().solve(rhs);
  Eigen::Matrix3Xd q = sol.topRows(n).transpose();
  SP_CHECK(q.allFinite(), "fit produced non-finite control points (degenerate input)");
  return UniformBspline(std::move(q), t0_s, dt_s, kDegree);
}

namespace {

/// Trapezoidal speed profile along a path of length L: from speed v0 accelerate at a to v, cruise,
/// decelerate at a to rest at L (triangular when L is short; a harder brake if v0 cannot stop).
class SpeedProfile {
 public:
  SpeedProfile(double length, double v0, double v, double a) : length_(length), v0_(v0), a_(a) {
    v_ = std::max(v, v0);
    if (v0 * v0 / (2.0 * a) >= length) {
      // Cannot even stop in time at a: brake at the deceleration that stops exactly at L.
      v_ = v0;
      t1_ = 0.0;
      t2_ = 0.0;
      brake_ = length > 0.0 ? v0 * v0 / (2.0 * length) : 1.0;
      total_ = length > 0.0 ? v0 / brake_ : 0.0;
      return;
    }
    brake_ = a;
    double s_acc = (v_ * v_ - v0 * v0) / (2.0 * a);
    double s_dec = v_ * v_ / (2.0 * a);
    if (s_acc + s_dec > length) {
      v_ = std::sqrt((2.0 * a * length + v0 * v0) / 2.0);
      s_acc = (v_ * v_ - v0 * v0) / (2.0 * a);
      s_dec = v_ * v_ / (2.0 * a);
    }
    t1_ = (v_ - v0) / a;
    t2_ = t1_ + (length - s_acc - s_dec) / v_;
    total_ = t2_ + v_ / a;
  }
  [[nodiscard]] double totalTime() const { return total_; }
  /// Arc length reached at time t in [0, totalTime()].
  [[nodiscard]] double arcLength(double t) const {
    if (t <= 0.0) return 0.0;
    if (t >= total_) return length_;
    if (t < t1_) return v0_ * t + 0.5 * a_ * t * t;
    const double s1 = v0_ * t1_ + 0.5 * a_ * t1_ * t1_;
    if (t < t2_) return s1 + v_ * (t - t1_);
    const double s2 = s1 + v_ * (t2_ - t1_);
    const double td = t - t2_;
    return std::min(length_, s2 + v_ * td - 0.5 * brake_ * td * td);
  }

 private:
  double length_, v0_, a_;
  double v_ = 0.0, brake_ = 0.0, t1_ = 0.0, t2_ = 0.0, total_ = 0.0;
};

}  // namespace

UniformBspline pathToBspline(const Path& path, const KinematicState& start, double t0_s,
                             const PathFitOptions& options) {
  SP_CHECK(!path.empty(), "pathToBspline: empty path");
  SP_CHECK(options.nominal_speed_mps > 0.0 && std::isfinite(options.nominal_speed_mps),
           "nominal_speed_mps = {} must be positive", options.nominal_speed_mps);
  SP_CHECK(options.nominal_acceleration_mps2 > 0.0,
           "nominal_acceleration_mps2 = {} must be positive", options.nominal_acceleration_mps2);
  SP_CHECK(options.control_point_spacing_m > 0.0 && std::isfinite(options.control_point_spacing_m),
           "control_point_spacing_m = {} must be positive", options.control_point_spacing_m);
  SP_CHECK(start.pos_m.allFinite() && start.vel_mps.allFinite() && start.acc_mps2.allFinite(),
           "pathToBspline: start state not finite");
  for (size_t i = 0; i < path.size(); ++i) {
    SP_CHECK(path[i].allFinite(), "path point {} is not finite", i);
  }
  Path with_start = path;
  with_start.front() = start.pos_m;
  const double length = pathLength(with_start);
  // Initial speed along the path (the fit enforces the full start velocity anyway).
  double v0 = 0.0;
  if (length > 0.0) {
    const Vec3 dir = (pointAtArcLength(with_start, std::min(length, 1e-3)) - start.pos_m);
    if (dir.norm() > 0.0) v0 = std::max(0.0, start.vel_mps.dot(dir.normalized()));
  }
  const SpeedProfile profile(length, std::min(v0, options.nominal_speed_mps),
                             options.nominal_speed_mps, options.nominal_acceleration_mps2);
  const double nominal_dt = options.knot_span_s > 0.0
                                ? options.knot_span_s
                                : options.control_point_spacing_m / options.nominal_speed_mps;
  const int intervals =
      std::max(3, static_cast<int>(std::ceil(profile.totalTime() / nominal_dt - 1e-9)));
  // A fixed knot span keeps dt exact (the last samples then rest at the path end).
  const double dt = options.knot_span_s > 0.0   ? options.knot_span_s
                    : profile.totalTime() > 0.0 ? std::max(profile.totalTime() / intervals, 1e-3)
                                                : nominal_dt;
  std::vector<Vec3> samples;
  samples.reserve(static_cast<size_t>(intervals) + 1);
  for (int k = 0; k <= intervals; ++k) {
    samples.push_back(pointAtArcLength(with_start, profile.arcLength(k * dt)));
  }
  samples.back() = path.back();
  KinematicState end;
  end.pos_m = path.back();
  return UniformBspline::fit(samples, t0_s, dt, start, end);
}

}  // namespace swarmplan::traj
