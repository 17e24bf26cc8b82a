// Basic numeric aliases shared by every module.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace swarmplan {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;
using Mat3 = Eigen::Matrix3d;
using Vec3i = Eigen::Vector3i;
/// Simulated or wall time in seconds.
using TimeS = double;
/// A polyline in 3-D, e.g. a front-end path.
using Path = std::vector<Vec3>;

}  // namespace swarmplan
