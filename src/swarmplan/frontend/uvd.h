// Uniform Visibility Deformation (UVD) equivalence of two paths with the same end points
// (Zhou et al., "Robust Real-time UAV Replanning Using Guided Gradient-based Optimization and
// Topological Paths", ICRA 2020): both paths are resampled to N points by arc length and the
// paths are equivalent when every pair of corresponding points sees each other.
#pragma once

#include "swarmplan/common/types.h"
#include "swarmplan/frontend/visibility.h"
#include "swarmplan/map/occupancy_grid.h"

namespace swarmplan::frontend {

struct UvdOptions {
  /// Corresponding point pairs per metre of the longer path = points_per_resolution / resolution.
  double points_per_resolution = 1.0;
  /// Cap on N, the number of corresponding point pairs (>= 2).
  int max_points = 100;
};

/// True when a and b are UVD-equivalent on `grid` (the grid inflated by the drone radius).
/// Empty paths are never equivalent.
bool uvdEquivalent(const Path& a, const Path& b, const map::OccupancyGrid& grid,
                   const UvdOptions& options = {});
/// Same, with a prepared checker (no per-call set-up; what Topo-PRM uses).
bool uvdEquivalent(const Path& a, const Path& b, const VisibilityChecker& visibility,
                   const UvdOptions& options = {});

}  // namespace swarmplan::frontend
