#include "swarmplan/common/polyline.h"

#include <algorithm>

#include "swarmplan/common/check.h"

namespace swarmplan {

double pathLength(const Path& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

Vec3 pointAtArcLength(const Path& path, double s) {
  SP_CHECK(!path.empty(), "pointAtArcLength: empty path");
  ArcLengthCursor cursor(path);
  return cursor.at(s);
}

Vec3 ArcLengthCursor::at(double s) {
  const Path& p = *path_;
  if (p.size() == 1 || s <= 0.0) return p.front();
  while (segment_ + 1 < p.size()) {
    const double seg_len = (p[segment_ + 1] - p[segment_]).norm();
    if (s <= segment_start_s_ + seg_len || segment_ + 2 == p.size()) {
      if (seg_len <= 0.0) return p[segment_ + 1];
      const double u = std::clamp((s - segment_start_s_) / seg_len, 0.0, 1.0);
      return p[segment_] + u * (p[segment_ + 1] - p[segment_]);
    }
    segment_start_s_ += seg_len;
    ++segment_;
  }
  return p.back();
}

Path resampleByArcLength(const Path& path, int num_points) {
  SP_CHECK(!path.empty(), "cannot resample an empty path");
  SP_CHECK(num_points >= 2, "num_points = {} must be >= 2", num_points);
  Path out;
  out.reserve(static_cast<std::size_t>(num_points));
  const double length = pathLength(path);
  ArcLengthCursor cursor(path);
  for (int i = 0; i < num_points; ++i) {
    out.push_back(cursor.at(length * static_cast<double>(i) / (num_points - 1)));
  }
  if (length > 0.0) out.back() = path.back();
  return out;
}

}  // namespace swarmplan
