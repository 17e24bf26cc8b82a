#include "swarmplan/dds/swarm_recorder.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swarmplan::dds {
namespace {

DdsTransportOptions listenerOptions() {
  DdsTransportOptions o;
  o.agent_id = o.limits.max_agent_id;  // no drone has it; the recorder never publishes
  o.trajectory_depth = 64;             // take bursts of every drone without losing any
  return o;
}

constexpr int kNoOwnId = -1;  // the recorder is no drone

}  // namespace

swarm::MessageVerdict plausibleState(const DroneStateMsg& st, double now,
                                     const swarm::MessageCheckOptions& c) {
  using V = swarm::MessageVerdict;
  if (st.agent_id < 0 || st.agent_id > c.max_agent_id) return V::kNotInRoster;
  if (!c.roster.empty() &&
      std::find(c.roster.begin(), c.roster.end(), st.agent_id) == c.roster.end()) {
    return V::kNotInRoster;
  }
  if (!std::isfinite(st.stamp_s) || !st.position_m.allFinite() || !st.velocity_mps.allFinite()) {
    return V::kNonFinite;
  }
  if (st.stamp_s > now + c.max_future_stamp_s) return V::kStampInFuture;
  if (st.stamp_s < now - c.max_stamp_age_s) return V::kStampTooOld;
  if ((c.bounds_min.array() <= c.bounds_max.array()).all()) {
    const Vec3 lo = c.bounds_min.array() - c.bounds_margin_m;
    const Vec3 hi = c.bounds_max.array() + c.bounds_margin_m;
    if ((st.position_m.array() < lo.array()).any() || (st.position_m.array() > hi.array()).any()) {
      return V::kOutOfBounds;
    }
  }
  if (c.v_max_mps > 0.0 && st.velocity_mps.norm() > c.v_max_mps * c.dynamics_tolerance) {
    return V::kTooFast;
  }
  return V::kAccepted;
}

SwarmRecorder::SwarmRecorder(const ParticipantOptions& participant, std::vector<Vec3> starts,
                             const std::string& trajectories_jsonl, std::function<double()> clock,
                             swarm::MessageCheckOptions check)
    : clock_(std::move(clock)),
      check_(std::move(check)),
      participant_(participant),
      transport_(participant_, listenerOptions()),
      resampler_(std::move(starts)) {
  if (!trajectories_jsonl.empty()) trajs_ = std::make_unique<AtomicFile>(trajectories_jsonl);
}

SwarmRecorder::~SwarmRecorder() { stop(); }

void SwarmRecorder::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { loop(); });
}

void SwarmRecorder::stop() {
  quit_.store(true);
  if (thread_.joinable()) thread_.join();
}

void SwarmRecorder::commitTrajectories() {
  stop();
  if (!trajs_) return;
  if (!trajs_error_.empty()) throw IoError(trajs_error_);
  trajs_->commit();
}

void SwarmRecorder::writeTrajectory(const traj::TrajectoryMsg& m) {
  try {
    trajs_->stream() << traj::toJsonString(m) << '\n';
    trajs_->check();
  } catch (const IoError& e) {
    trajs_error_ = e.what();  // reported now, thrown by commitTrajectories()
    fmt::print(stderr, "error: {}\n", trajs_error_);
  }
}

std::vector<traj::TrajectoryMsg> SwarmRecorder::admit(std::vector<traj::TrajectoryMsg> msgs,
                                                      double now) {
  std::vector<traj::TrajectoryMsg> kept;
  for (auto& m : msgs) {
    swarm::MessageVerdict v = swarm::checkMessage(m, kNoOwnId, now, check_);
    swarm::SenderRecord& sender = senders_[m.agent_id];
    if (v == swarm::MessageVerdict::kAccepted) v = swarm::checkOrder(sender, m, check_);
    if (v != swarm::MessageVerdict::kAccepted) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++counts_.rejected_by_reason[swarm::toString(v)];
      continue;
    }
    swarm::recordAccepted(sender, m);
    kept.push_back(std::move(m));
  }
  return kept;
}

void SwarmRecorder::loop() {
  while (!quit_.load()) {
    transport_.waitForData(0.01);
    const double now = clock_();
    auto states = transport_.pollStates(now);
    auto msgs = admit(transport_.poll(now), now);
    for (const auto& m : msgs) {
      if (trajs_ && trajs_error_.empty()) writeTrajectory(m);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    for (const DroneStateMsg& s : states) {
      const swarm::MessageVerdict v = plausibleState(s, now, check_);
      if (v != swarm::MessageVerdict::kAccepted) {
        ++counts_.rejected_by_reason[swarm::toString(v)];
        ++counts_.states_ignored;
        continue;
      }
      if (resampler_.add(s.agent_id, s.stamp_s, s.position_m, s.velocity_mps)) {
        ++counts_.states;
      } else {
        ++counts_.states_ignored;
      }
      if (s.agent_id >= 0 && static_cast<std::size_t>(s.agent_id) < resampler_.agents()) {
        counts_.last_status[s.agent_id] = s.status;
      }
    }
    counts_.trajectories += msgs.size();
    for (auto& m : msgs) {
      if (m.isCommitted()) {
        auto it = counts_.last_committed.find(m.agent_id);
        if (it == counts_.last_committed.end() || it->second.seq < m.seq) {
          counts_.last_committed[m.agent_id] = std::move(m);
        }
      }
    }
    counts_.rejected = transport_.counters().rejected() + transport_.counters().states_rejected;
    state_latency_ = transport_.stateLatency();
    traj_latency_ = transport_.trajectoryLatency();
  }
}

runtime::StateResampler SwarmRecorder::states() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return resampler_;
}

RecorderCounts SwarmRecorder::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

LatencySummary SwarmRecorder::stateLatency() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_latency_;
}

LatencySummary SwarmRecorder::trajectoryLatency() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return traj_latency_;
}

}  // namespace swarmplan::dds
