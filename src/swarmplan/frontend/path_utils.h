// Polyline helpers shared by the Topo-PRM and A* front ends: length, arc-length resampling and
// visibility shortcutting (with an optional push away from obstacles).
#pragma once

#include <cstddef>

#include "swarmplan/common/types.h"
#include "swarmplan/frontend/visibility.h"
#include "swarmplan/map/distance_field.h"

namespace swarmplan::frontend {

/// Sum of segment lengths in metres (0 for fewer than two points).
double pathLength(const Path& path);

/// Walks a polyline by increasing arc length without allocating. Queries must be non-decreasing
/// between calls to reset().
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
/// points. A single-point path is repeated. SP_CHECKs a non-empty path.
Path resampleByArcLength(const Path& path, int num_points);

/// Points along the polyline at most `step_m` apart, keeping every original vertex.
Path discretize(const Path& path, double step_m);

struct ShortcutOptions {
  /// Spacing of the candidate points along the input path, metres (<= 0: grid resolution).
  double step_m = 0.0;
  /// Kept points closer than this to an obstacle are pushed along the distance gradient, metres
  /// (0 disables pushing; pushing also needs a distance field).
  double push_clearance_m = 0.3;
  /// Upper bound on candidate points per path (the step grows for very long paths).
  int max_points = 2000;
};

/// Greedy visibility shortcutting: from the last kept point, scan the candidate points in order
/// and keep the one before the first that is not visible (stopping at the first invisible one,
/// rather than jumping to the farthest visible one, keeps the path in its homotopy class), push it
/// off obstacles when it is too close (only when the pushed point keeps every needed visibility),
/// and repeat. Every segment of the result is visible when every segment of the input is. Paths
/// with <= 2 points are returned unchanged.
Path shortcutPath(const Path& path, const VisibilityChecker& visibility,
                  const map::DistanceField* field, const ShortcutOptions& options = {});

}  // namespace swarmplan::frontend
