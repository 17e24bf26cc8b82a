#include "swarmplan/frontend/path_utils.h"

#include <algorithm>
#include <cmath>

#include "swarmplan/common/check.h"

namespace swarmplan::frontend {

Path discretize(const Path& path, double step_m) {
  SP_CHECK(step_m > 0.0, "step_m = {} must be positive", step_m);
  Path out;
  if (path.empty()) return out;
  out.push_back(path.front());
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec3 d = path[i] - path[i - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / step_m)));
    for (int k = 1; k < n; ++k) out.push_back(path[i - 1] + d * (static_cast<double>(k) / n));
    out.push_back(path[i]);
  }
  return out;
}

Path shortcutPath(const Path& path, const VisibilityChecker& visibility,
                  const map::DistanceField* field, const ShortcutOptions& options) {
  if (path.size() <= 2) return path;
  const double length = pathLength(path);
  double step = options.step_m > 0.0 ? options.step_m : visibility.resolution();
  if (options.max_points > 1) step = std::max(step, length / options.max_points);
  if (!(step > 0.0)) return path;
  const Path dense = discretize(path, step);
  const std::size_t n = dense.size();

  Path out;
  out.push_back(dense.front());
  Vec3 anchor = dense.front();
  std::size_t i = 1;
  while (i < n) {
    std::size_t j = i;
    while (j < n && visibility.visible(anchor, dense[j])) ++j;
    if (j == n) {
      out.push_back(dense.back());
      break;
    }
    if (j == i) {
      // Cannot happen when the input segments are visible; keep the input rather than guess.
      return path;
    }
    Vec3 keep = dense[j - 1];
    if (field != nullptr && options.push_clearance_m > 0.0) {
      Vec3 grad;
      const double d = field->distanceAndGradient(keep, &grad);
      const double gn = grad.norm();
      if (d < options.push_clearance_m && gn > 1e-9) {
        const Vec3 pushed = keep + grad * ((options.push_clearance_m - d) / gn);
        if (visibility.visible(anchor, pushed) && visibility.visible(pushed, dense[j])) {
          keep = pushed;
        }
      }
    }
    out.push_back(keep);
    anchor = keep;
    i = j;
  }
  return out;
}

}  // namespace swarmplan::frontend
