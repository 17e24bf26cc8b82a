#include "swarmplan/runtime/px4_frame.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "swarmplan/common/stats.h"

namespace swarmplan::runtime {
namespace {

double wrapPi(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

}  // namespace

Vec3 nedToEnu(const Vec3& v) { return {v.y(), v.x(), -v.z()}; }
Vec3 enuToNed(const Vec3& v) { return {v.y(), v.x(), -v.z()}; }
double enuYawToNed(double yaw_enu) { return wrapPi(std::numbers::pi / 2.0 - yaw_enu); }
double nedYawToEnu(double yaw_ned) { return wrapPi(std::numbers::pi / 2.0 - yaw_ned); }

Px4LocalFrame Px4LocalFrame::under(const Vec3& start, double ground_z, const Vec3& first_ned) {
  return Px4LocalFrame{Vec3(start.x(), start.y(), ground_z) - nedToEnu(first_ned)};
}

Px4Setpoint sampleSetpoint(const traj::UniformBspline& reference, TimeS t,
                           const Px4LocalFrame& frame, double* yaw_enu, double yaw_speed_mps) {
  Px4Setpoint s;
  s.position_ned = frame.toLocal(reference.position(t));
  const Vec3 v = reference.velocity(t);
  s.velocity_ned = enuToNed(v);
  s.acceleration_ned = enuToNed(reference.acceleration(t));
  if (std::hypot(v.x(), v.y()) > yaw_speed_mps) *yaw_enu = std::atan2(v.y(), v.x());
  s.yaw_ned = enuYawToNed(*yaw_enu);
  return s;
}

Px4Setpoint holdSetpoint(const Vec3& position, const Px4LocalFrame& frame, double yaw_enu) {
  Px4Setpoint s;
  s.position_ned = frame.toLocal(position);
  s.yaw_ned = enuYawToNed(yaw_enu);
  return s;
}

double TrackingError::max() const {
  return samples_.empty() ? 0.0 : *std::max_element(samples_.begin(), samples_.end());
}

double TrackingError::p99() const { return quantile(samples_, 0.99); }

}  // namespace swarmplan::runtime
