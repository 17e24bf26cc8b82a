#include "swarmplan/swarm/outbox.h"

#include <algorithm>
#include <cmath>

namespace swarmplan::swarm {

using traj::TrajectoryMsg;
using traj::UniformBspline;

Outbox::Outbox(OutboxOptions options, TimeS t0) : options_(options), last_committed_pub_s_(t0) {}

void Outbox::publishOpening(const UniformBspline& committed, TimeS now,
                            std::vector<TrajectoryMsg>* out) {
  if (brake_queued_) {
    out->push_back(make(committed, TrajectoryMsg::Kind::kBrake, now));
    brake_queued_ = false;
  } else if (published_ == 0) {
    out->push_back(make(committed, TrajectoryMsg::Kind::kCommitted, now));
  }
}

void Outbox::publishNew(const UniformBspline& pending, TimeS now, std::vector<TrajectoryMsg>* out) {
  out->push_back(make(pending, TrajectoryMsg::Kind::kNew, now));
}

void Outbox::publishCommitted(const UniformBspline& committed, TimeS now,
                              std::vector<TrajectoryMsg>* out) {
  out->push_back(make(committed, TrajectoryMsg::Kind::kCommitted, now));
}

bool Outbox::republishIfDue(const UniformBspline& committed, TimeS now, bool under_check,
                            std::vector<TrajectoryMsg>* out) {
  if (options_.republish_period_s <= 0.0 || under_check ||
      now - last_committed_pub_s_ < options_.republish_period_s - 1e-9) {
    return false;
  }
  publishCommitted(committed, now, out);
  ++republished_;
  return true;
}

TrajectoryMsg Outbox::make(const UniformBspline& spline, TrajectoryMsg::Kind kind, TimeS now) {
  ++published_;
  if (kind != TrajectoryMsg::Kind::kNew) last_committed_pub_s_ = now;
  return TrajectoryMsg::fromBspline(trimmedForMessage(spline, now, options_.history_s), options_.id,
                                    ++seq_, kind, now, options_.radius_m);
}

void trimHistory(UniformBspline* committed, TimeS now, double history_s) {
  const double dt = committed->knotSpan();
  const int drop = static_cast<int>(std::floor((now - history_s - committed->startTime()) / dt));
  const int keep_min = committed->degree() + 1;
  const int n = committed->numControlPoints();
  const int k = std::clamp(drop, 0, n - keep_min);
  if (k <= 0) return;
  const Eigen::Matrix3Xd q = committed->controlPoints().rightCols(n - k);
  const double t0 = committed->startTime() + k * dt;
  *committed = UniformBspline(q, t0, dt, committed->degree());
}

UniformBspline trimmedForMessage(const UniformBspline& spline, TimeS now, double history_s) {
  const double keep_from = now - history_s - 1.0;
  if (spline.startTime() >= keep_from) return spline;
  // A committed trajectory ends at rest, so rest points appended to cover now do not change
  // it; then the knots before keep_from are dropped.
  const double dt = spline.knotSpan();
  const int n = spline.numControlPoints();
  const int extra = std::max(0, static_cast<int>(std::ceil((now - spline.endTime()) / dt)) + 1);
  Eigen::Matrix3Xd q(3, n + extra);
  q.leftCols(n) = spline.controlPoints();
  for (int i = 0; i < extra; ++i) q.col(n + i) = spline.controlPoint(n - 1);
  const int drop = std::clamp(static_cast<int>(std::floor((keep_from - spline.startTime()) / dt)),
                              0, n + extra - spline.degree() - 1);
  return UniformBspline(q.rightCols(n + extra - drop), spline.startTime() + drop * dt, dt,
                        spline.degree());
}

}  // namespace swarmplan::swarm
