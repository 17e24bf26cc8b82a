// Trajectory-vs-trajectory proximity in absolute time. Both trajectories are taken to be at rest
// at their end points after they end (committed trajectories end at rest) and at their start
// points before they begin.
#pragma once

#include <optional>

#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::traj {

/// Rounding slack of a convex-hull bound: a sampled position is a rounded convex combination of
/// its segment's control points, so it can lie outside their box by ~1e-15 m.
inline constexpr double kHullSlackM = 1e-9;

/// Distance between two axis-aligned boxes (0 when they overlap).
inline double boxDistance(const Vec3& lo_a, const Vec3& hi_a, const Vec3& lo_b, const Vec3& hi_b) {
  return (lo_a - hi_b).cwiseMax(lo_b - hi_a).cwiseMax(0.0).norm();
}

/// Minimum centre distance between a and b over [t_from, t_to], sampled every step_s (and at
/// both ends). +infinity for an empty interval.
double minDistance(const UniformBspline& a, const UniformBspline& b, double t_from, double t_to,
                   double step_s = 0.02);

/// The first sampled time >= t_from (until both have ended) at which a and b are closer than
/// separation_m; nullopt when they never are.
std::optional<double> firstConflictTime(const UniformBspline& a, const UniformBspline& b,
                                        double t_from, double separation_m, double step_s = 0.02);

/// True when a and b come closer than separation_m anywhere from t_from until both have ended.
bool conflicts(const UniformBspline& a, const UniformBspline& b, double t_from, double separation_m,
               double step_s = 0.02);

}  // namespace swarmplan::traj
