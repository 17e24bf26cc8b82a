// Voxel traversal along a segment (Amanatides & Woo 1987).
#pragma once

#include <functional>
#include <optional>

#include "swarmplan/common/types.h"
#include "swarmplan/map/occupancy_grid.h"

namespace swarmplan::map {

/// Visits, in order, every voxel the segment a->b passes through (including the voxels of a and
/// b). The visitor returns false to stop early. Returns false if it was stopped.
bool traverse(const OccupancyGrid& grid, const Vec3& a, const Vec3& b,
              const std::function<bool(const Vec3i&)>& visit);

/// True when every voxel the segment a->b crosses is free (and inside the grid).
bool lineOfSight(const OccupancyGrid& grid, const Vec3& a, const Vec3& b);

/// First point where the ray from origin along dir (any length) enters an occupied voxel, within
/// max_range_m; nullopt when nothing is hit.
std::optional<Vec3> castRay(const OccupancyGrid& grid, const Vec3& origin, const Vec3& dir,
                            double max_range_m);

}  // namespace swarmplan::map
