// Exact signed distance to the obstacle shapes (boxes, cylinders), capped: distance(p) is
// min(true signed distance, cap_m). A 2-D bucket grid over the world's x-y bounds lists, per
// cell, the obstacles whose footprint comes within cap_m of the cell, so a query costs a few
// shape distances instead of one per obstacle. Points outside the x-y bounds are answered by
// brute force. The planner's CHECK uses it when the obstacle shapes are known (ground truth):
// unlike the voxel ESDF, it never overestimates the clearance near corners.
#pragma once

#include <vector>

#include "swarmplan/map/distance_field.h"
#include "swarmplan/map/obstacles.h"

namespace swarmplan::map {

class ObstacleField final : public DistanceField {
 public:
  /// `obstacles` are copied. cap_m > 0; cell_m > 0 is the bucket size.
  ObstacleField(std::vector<Obstacle> obstacles, const Bounds& bounds, double cap_m = 1.0,
                double cell_m = 1.0);

  /// min(exact signed distance, cap).
  [[nodiscard]] double distance(const Vec3& p) const override;
  /// The gradient is the central difference of distance() (1e-4 m step); zero beyond the cap.
  double distanceAndGradient(const Vec3& p, Vec3* grad) const override;

  [[nodiscard]] double cap() const { return cap_m_; }

 private:
  std::vector<Obstacle> obstacles_;
  Bounds bounds_;
  double cap_m_;
  double cell_m_;
  int nx_ = 0;
  int ny_ = 0;
  std::vector<std::vector<int>> cells_;  // obstacle indices per cell, row-major in x
};

}  // namespace swarmplan::map
