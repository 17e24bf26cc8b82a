// Polyline (Path) geometry shared by the front ends and the B-spline fitting: length, the point
// at an arc length, and arc-length resampling.
#pragma once

#include <cstddef>

#include "swarmplan/common/types.h"

namespace swarmplan {

/// Sum of segment lengths in metres (0 for fewer than two points).
double pathLength(const Path& path);

/// The point at arc length s along a polyline (clamped to its ends). SP_CHECKs a non-empty path.
Vec3 pointAtArcLength(const Path& path, double s);

/// Walks a polyline by increasing arc length without allocating or rescanning: amortized O(1)
/// per query. Queries must be non-decreasing between calls to reset().
class ArcLengthCursor {
 public:
  explicit ArcLengthCursor(const Path& path) : path_(&path) {}
  void reset() {
    segment_ = 0;
    segment_start_s_ = 0.0;
  }
  /// Point at arc length s (clamped to [0, length]).
  Vec3 at(double s);

 private:
  const Path* path_;
  std::size_t segment_ = 0;
  double segment_start_s_ = 0.0;
};

/// `num_points` (>= 2) points evenly spaced by arc length, first and last equal to the path's end
/// points. A zero-length path gives num_points copies of its first point. SP_CHECKs a non-empty
/// path.
Path resampleByArcLength(const Path& path, int num_points);

}  // namespace swarmplan
