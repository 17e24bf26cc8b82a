#include "swarmplan/traj/trajectory_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmplan::traj {

double minDistance(const UniformBspline& a, const UniformBspline& b, double t_from, double t_to,
                   double step_s) {
  if (a.empty() || b.empty() || t_to < t_from) return std::numeric_limits<double>::infinity();
  double best = std::numeric_limits<double>::infinity();
  const int n = std::max(1, static_cast<int>(std::ceil((t_to - t_from) / step_s)));
  for (int k = 0; k <= n; ++k) {
    const double t = std::min(t_to, t_from + k * step_s);
    best = std::min(best, (a.position(t) - b.position(t)).norm());
  }
  return best;
}

std::optional<double> firstConflictTime(const UniformBspline& a, const UniformBspline& b,
                                        double t_from, double separation_m, double step_s) {
  if (a.empty() || b.empty()) return std::nullopt;
  const double t_to = std::max({a.endTime(), b.endTime(), t_from});
  const int n = std::max(1, static_cast<int>(std::ceil((t_to - t_from) / step_s)));
  for (int k = 0; k <= n; ++k) {
    const double t = std::min(t_to, t_from + k * step_s);
    if ((a.position(t) - b.position(t)).norm() < separation_m) return t;
  }
  return std::nullopt;
}

bool conflicts(const UniformBspline& a, const UniformBspline& b, double t_from, double separation_m,
               double step_s) {
  return firstConflictTime(a, b, t_from, separation_m, step_s).has_value();
}

}  // namespace swarmplan::traj
