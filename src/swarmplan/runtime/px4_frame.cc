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

void TrackingLag::add(double t_s, const Vec3& x, std::shared_ptr<const traj::UniformBspline> ref) {
  samples_.push_back({t_s, x, std::move(ref)});
}

double TrackingLag::estimateS(double max_lag_s, double min_speed_mps) const {
  double best_tau = -1.0, best = 1e300;
  for (double tau = 0.0; tau <= max_lag_s + 1e-9; tau += 0.01) {
    double sum = 0.0;
    int n = 0;
    for (const Sample& s : samples_) {
      if (s.ref->velocity(s.t_s).norm() < min_speed_mps) continue;
      sum += (s.x - s.ref->position(s.t_s - tau)).norm();
      ++n;
    }
    if (n < 50) return -1.0;
    if (sum / n < best) {
      best = sum / n;
      best_tau = tau;
    }
  }
  return best_tau;
}

double TrackingError::max() const {
  return samples_.empty() ? 0.0 : *std::max_element(samples_.begin(), samples_.end());
}

double TrackingError::p99() const { return quantile(samples_, 0.99); }

}  // namespace swarmplan::runtime
