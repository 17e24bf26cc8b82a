#include "swarmplan/frontend/uvd.h"

#include <algorithm>
#include <cmath>

#include "swarmplan/common/check.h"
#include "swarmplan/frontend/path_utils.h"

namespace swarmplan::frontend {

bool uvdEquivalent(const Path& a, const Path& b, const map::OccupancyGrid& grid,
                   const UvdOptions& options) {
  return uvdEquivalent(a, b, VisibilityChecker(grid), options);
}

bool uvdEquivalent(const Path& a, const Path& b, const VisibilityChecker& visibility,
                   const UvdOptions& options) {
  SP_CHECK(options.max_points >= 2, "UvdOptions::max_points = {} must be >= 2", options.max_points);
  SP_CHECK(options.points_per_resolution > 0.0,
           "UvdOptions::points_per_resolution = {} must be > 0", options.points_per_resolution);
  if (a.empty() || b.empty()) return false;
  const double la = pathLength(a);
  const double lb = pathLength(b);
  const double longer = std::max(la, lb);
  const double per_metre = options.points_per_resolution / visibility.resolution();
  const double wanted = std::ceil(longer * per_metre) + 1.0;
  const int n = static_cast<int>(std::clamp(wanted, 2.0, static_cast<double>(options.max_points)));

  // Coarse-to-fine order (strides 16, 8, 4, 2, 1) so that distinct classes are rejected after a
  // few checks; each pass walks both paths forward once, without allocating.
  ArcLengthCursor ca(a);
  ArcLengthCursor cb(b);
  const double inv = 1.0 / (n - 1);
  for (int stride = 16; stride >= 1; stride /= 2) {
    ca.reset();
    cb.reset();
    for (int i = 0; i < n; i += stride) {
      if (stride < 16 && (i / stride) % 2 == 0) continue;  // done in a coarser pass
      const double u = i * inv;
      if (!visibility.visible(ca.at(u * la), cb.at(u * lb))) return false;
    }
  }
  return true;
}

}  // namespace swarmplan::frontend
