#include "swarmplan/traj/trajectory_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmplan::traj {
namespace {

/// A lower bound on the distance between a and b at every instant at which a is in segment sa
/// and b in segment sb: the distance between the axis-aligned boxes of the two segments'
/// control points (each point of a segment lies in its control points' convex hull).
class SegmentPairBound {
 public:
  SegmentPairBound(const UniformBspline& a, const UniformBspline& b) : a_(a), b_(b) {}

  /// The bound for the segments that hold a(t) and b(t) (times clamped like position()).
  double at(double t) {
    double u = 0.0;
    const int sa = a_.locate(t, &u);
    const int sb = b_.locate(t, &u);
    if (sa != sa_ || sb != sb_) {
      sa_ = sa;
      sb_ = sb;
      bound_m_ = boxDistance(sa, sb);
    }
    return bound_m_;
  }

  /// The first time after which a or b may be in another segment than at the last at(): the
  /// earlier of the two segments' ends (+infinity once both are in their last segment).
  [[nodiscard]] double segmentsEnd() const {
    const auto end = [](const UniformBspline& s, int seg) {
      return seg + 1 < s.numSegments() ? s.startTime() + (seg + 1) * s.knotSpan()
                                       : std::numeric_limits<double>::infinity();
    };
    return std::min(end(a_, sa_), end(b_, sb_));
  }

  /// The last sample index k (t = t_from + k·step_s) before which no sample after `k` leaves
  /// the current segments: every index in (k, skipTo(k)) may be skipped when the bound rules
  /// them out. Conservative by one sample against rounding at the boundary.
  [[nodiscard]] int skipTo(int k, double t_from, double step_s, int n) const {
    const double end = segmentsEnd();
    if (!std::isfinite(end)) return n + 1;
    const double last_inside = std::floor((end - t_from) / step_s) - 1.0;
    return std::max(k + 1, static_cast<int>(std::min(last_inside, static_cast<double>(n + 1))));
  }

 private:
  double boxDistance(int sa, int sb) const {
    const auto qa = a_.controlPoints().middleCols(sa, a_.degree() + 1);
    const auto qb = b_.controlPoints().middleCols(sb, b_.degree() + 1);
    return traj::boxDistance(qa.rowwise().minCoeff(), qa.rowwise().maxCoeff(),
                             qb.rowwise().minCoeff(), qb.rowwise().maxCoeff());
  }

  const UniformBspline& a_;
  const UniformBspline& b_;
  int sa_ = -1;
  int sb_ = -1;
  double bound_m_ = 0.0;
};

}  // namespace

double minDistance(const UniformBspline& a, const UniformBspline& b, double t_from, double t_to,
                   double step_s) {
  if (a.empty() || b.empty() || t_to < t_from) return std::numeric_limits<double>::infinity();
  double best = std::numeric_limits<double>::infinity();
  SegmentPairBound bound(a, b);
  const int n = std::max(1, static_cast<int>(std::ceil((t_to - t_from) / step_s)));
  for (int k = 0; k <= n;) {
    const double t = std::min(t_to, t_from + k * step_s);
    // Samples whose segments' boxes are farther apart than the best so far cannot lower it.
    if (bound.at(t) > best + kHullSlackM) {
      k = bound.skipTo(k, t_from, step_s, n);
      continue;
    }
    best = std::min(best, (a.position(t) - b.position(t)).norm());
    ++k;
  }
  return best;
}

std::optional<double> firstConflictTime(const UniformBspline& a, const UniformBspline& b,
                                        double t_from, double separation_m, double step_s) {
  if (a.empty() || b.empty()) return std::nullopt;
  const double t_to = std::max({a.endTime(), b.endTime(), t_from});
  SegmentPairBound bound(a, b);
  const int n = std::max(1, static_cast<int>(std::ceil((t_to - t_from) / step_s)));
  for (int k = 0; k <= n;) {
    const double t = std::min(t_to, t_from + k * step_s);
    if (bound.at(t) > separation_m + kHullSlackM) {
      k = bound.skipTo(k, t_from, step_s, n);
      continue;
    }
    if ((a.position(t) - b.position(t)).norm() < separation_m) return t;
    ++k;
  }
  return std::nullopt;
}

bool conflicts(const UniformBspline& a, const UniformBspline& b, double t_from, double separation_m,
               double step_s) {
  return firstConflictTime(a, b, t_from, separation_m, step_s).has_value();
}

}  // namespace swarmplan::traj
