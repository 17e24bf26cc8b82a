// Yaw reference that turns the drone's heading towards its direction of travel (so a
// forward-looking camera sees where the drone goes), rate-limited. Clock-free: advanced in whole
// control periods by the simulation loop.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "swarmplan/common/types.h"

namespace swarmplan::sim {

struct HeadingOptions {
  double max_yaw_rate_rps = 120.0 * std::numbers::pi / 180.0;  ///< |psi'| bound
  double gain_per_s = 4.0;      ///< psi' = gain * (heading error), before the bound
  double min_speed_mps = 0.15;  ///< below this horizontal speed the heading is held
  double lookahead_s = 0.3;     ///< the simulator aims at the reference velocity this far ahead
};

/// Angle wrapped into (-pi, pi].
inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

class HeadingReference {
 public:
  HeadingReference(const HeadingOptions& options, double initial_yaw_rad)
      : options_(options), yaw_(wrapAngle(initial_yaw_rad)) {}

  /// Yaw rate towards the heading of `direction` (horizontal part), for the period starting now;
  /// held (rate 0) when its horizontal speed is below min_speed_mps.
  [[nodiscard]] double rateTowards(const Vec3& direction) const {
    const double speed = std::hypot(direction.x(), direction.y());
    if (!(speed >= options_.min_speed_mps)) return 0.0;
    const double error = wrapAngle(std::atan2(direction.y(), direction.x()) - yaw_);
    return std::clamp(options_.gain_per_s * error, -options_.max_yaw_rate_rps,
                      options_.max_yaw_rate_rps);
  }
  /// Advances the yaw reference by one period of h seconds at `rate`.
  void advance(double rate_rps, double h) { yaw_ = wrapAngle(yaw_ + rate_rps * h); }

  [[nodiscard]] double yaw() const { return yaw_; }

 private:
  HeadingOptions options_;
  double yaw_;
};

}  // namespace swarmplan::sim
