// Seeded random forest of boxes and vertical cylinders. Same seed, same forest on every machine
// (draws only through swarmplan::Rng).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "swarmplan/common/types.h"
#include "swarmplan/map/obstacles.h"

namespace swarmplan::map {

struct ForestOptions {
  int num_boxes = 100;          ///< rectangular obstacles
  int num_cylinders = 50;       ///< circular obstacles
  double box_side_min_m = 0.4;  ///< box footprint side lengths, uniform in [min, max]
  double box_side_max_m = 1.2;
  double cylinder_radius_min_m = 0.2;
  double cylinder_radius_max_m = 0.5;
  /// Obstacle top above bounds.min.z, uniform in [min, max]; min < 0 means full height.
  double height_min_m = -1.0;
  double height_max_m = -1.0;
  double clear_radius_m = 1.5;  ///< no obstacle within this horizontal distance of a clear point
  double min_gap_m = 0.6;       ///< minimum horizontal gap between obstacle footprints
  int max_attempts_per_obstacle = 1000;  ///< rejection-sampling budget before giving up
};

/// Thrown when the request cannot be met (too many obstacles for the area, bad sizes).
class GenerationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Places the obstacles inside `bounds` keeping `clear_points` free. Throws GenerationError when
/// an obstacle cannot be placed within its attempt budget.
std::vector<Obstacle> generateForest(const Bounds& bounds, const ForestOptions& options,
                                     const std::vector<Vec3>& clear_points, std::uint64_t seed);

}  // namespace swarmplan::map
