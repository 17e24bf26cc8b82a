#include "swarmplan/runtime/state_resampler.h"

#include <algorithm>
#include <cmath>

#include "swarmplan/common/check.h"

namespace swarmplan::runtime {

StateResampler::StateResampler(std::vector<Vec3> starts)
    : starts_(std::move(starts)), tracks_(starts_.size()), continuations_(starts_.size()) {}

void StateResampler::setContinuation(int agent, traj::UniformBspline spline) {
  continuations_.at(static_cast<std::size_t>(agent)) = std::move(spline);
}

bool StateResampler::add(int agent, double t_s, const Vec3& position, const Vec3& velocity) {
  if (agent < 0 || static_cast<std::size_t>(agent) >= tracks_.size()) return false;
  if (!std::isfinite(t_s) || !position.allFinite() || !velocity.allFinite()) return false;
  auto& track = tracks_[static_cast<std::size_t>(agent)];
  if (!track.empty() && t_s <= track.back().t_s) return false;
  track.push_back(Timed{t_s, position, velocity});
  return true;
}

double StateResampler::lastStampS(double t0_s) const {
  double last = t0_s;
  for (const auto& track : tracks_) {
    if (!track.empty()) last = std::max(last, track.back().t_s);
  }
  return last;
}

std::size_t StateResampler::samples(int agent) const {
  return tracks_.at(static_cast<std::size_t>(agent)).size();
}

void StateResampler::at(std::size_t agent, double t_s, std::size_t* cursor, Vec3* p,
                        Vec3* v) const {
  const auto& track = tracks_[agent];
  if (track.empty() || t_s < track.front().t_s) {
    *p = starts_[agent];
    v->setZero();
    return;
  }
  if (t_s > track.back().t_s && continuations_[agent]) {
    *p = continuations_[agent]->position(t_s);
    *v = continuations_[agent]->velocity(t_s);
    return;
  }
  if (t_s >= track.back().t_s) {
    *p = track.back().p;
    // At rest after the last sample only once the stream has ended; at the last sample itself
    // the drone moves as reported.
    *v = t_s == track.back().t_s ? track.back().v : Vec3::Zero();
    return;
  }
  // Grid times increase, so the bracketing pair only moves forward.
  while (*cursor + 1 < track.size() && track[*cursor + 1].t_s <= t_s) ++*cursor;
  const Timed& a = track[*cursor];
  const Timed& b = track[*cursor + 1];
  const double w = (t_s - a.t_s) / (b.t_s - a.t_s);
  *p = (1.0 - w) * a.p + w * b.p;
  *v = (1.0 - w) * a.v + w * b.v;
}

std::vector<analysis::StateSample> StateResampler::resample(double t0_s, double t1_s,
                                                            double rate_hz) const {
  SP_CHECK(rate_hz > 0.0 && std::isfinite(rate_hz), "resampling rate {} must be > 0", rate_hz);
  std::vector<analysis::StateSample> out;
  if (!(t1_s >= t0_s)) return out;
  const auto n = static_cast<std::int64_t>(std::floor((t1_s - t0_s) * rate_hz + 1e-9)) + 1;
  out.reserve(static_cast<std::size_t>(n));
  std::vector<std::size_t> cursors(tracks_.size(), 0);
  for (std::int64_t k = 0; k < n; ++k) {
    analysis::StateSample s;
    s.t_s = t0_s + static_cast<double>(k) / rate_hz;
    s.positions.resize(tracks_.size());
    s.velocities.resize(tracks_.size());
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      at(i, s.t_s, &cursors[i], &s.positions[i], &s.velocities[i]);
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace swarmplan::runtime
