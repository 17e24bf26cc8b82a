// Differential-flatness reference for the tracking controller from a B-spline trajectory.
#pragma once

#include "swarmplan/sim/se3_controller.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::sim {

/// Position, velocity, acceleration and jerk of `spline` at t; yaw held at `yaw_rad`.
inline FlatReference flatReference(const traj::UniformBspline& spline, double t,
                                   double yaw_rad = 0.0) {
  FlatReference r;
  r.position = spline.position(t);
  r.velocity = spline.velocity(t);
  r.acceleration = spline.acceleration(t);
  r.jerk = spline.jerk(t);
  r.yaw = yaw_rad;
  r.yaw_rate = 0.0;
  return r;
}

}  // namespace swarmplan::sim
