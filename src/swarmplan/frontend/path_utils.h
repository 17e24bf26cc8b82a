// Polyline helpers of the Topo-PRM and A* front ends: discretization and visibility
// shortcutting (with an optional push away from obstacles). Length and arc-length resampling:
// common/polyline.h.
#pragma once

#include <cstddef>

#include "swarmplan/common/polyline.h"
#include "swarmplan/common/types.h"
#include "swarmplan/frontend/visibility.h"
#include "swarmplan/map/distance_field.h"

namespace swarmplan::frontend {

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
