#include "swarmplan/dds/swarm_recorder.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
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

nlohmann::json latencyJson(const LatencySummary& l) {
  return {{"count", l.count}, {"p50_s", l.p50_s}, {"p99_s", l.p99_s}, {"max_s", l.max_s}};
}

void latencyFrom(const nlohmann::json& j, LatencySummary* l) {
  if (!j.is_object()) return;
  l->count = j.value("count", std::uint64_t{0});
  l->p50_s = j.value("p50_s", 0.0);
  l->p99_s = j.value("p99_s", 0.0);
  l->max_s = j.value("max_s", 0.0);
}

}  // namespace

nlohmann::json toJson(const RecorderCounts& c, const LatencySummary& states,
                      const LatencySummary& trajectories) {
  return {{"states", c.states},
          {"states_ignored", c.states_ignored},
          {"impostor_samples", c.impostor_samples},
          {"trajectories", c.trajectories},
          {"rejected", c.rejected},
          {"rejected_by_reason", c.rejected_by_reason},
          {"state_latency", latencyJson(states)},
          {"trajectory_latency", latencyJson(trajectories)}};
}

void fromJson(const nlohmann::json& j, RecorderCounts* c, LatencySummary* states,
              LatencySummary* trajectories) {
  if (!j.is_object()) return;
  try {
    c->states = j.value("states", std::uint64_t{0});
    c->states_ignored = j.value("states_ignored", std::uint64_t{0});
    c->impostor_samples = j.value("impostor_samples", std::uint64_t{0});
    c->trajectories = j.value("trajectories", std::uint64_t{0});
    c->rejected = j.value("rejected", std::uint64_t{0});
    if (j.contains("rejected_by_reason") && j["rejected_by_reason"].is_object()) {
      c->rejected_by_reason = j["rejected_by_reason"].get<std::map<std::string, int>>();
    }
    latencyFrom(j.value("state_latency", nlohmann::json()), states);
    latencyFrom(j.value("trajectory_latency", nlohmann::json()), trajectories);
  } catch (const nlohmann::json::exception&) {  // a damaged line: keep what was read
  }
}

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
                             swarm::MessageCheckOptions check, const std::string& recording_log)
    : clock_(std::move(clock)),
      check_(std::move(check)),
      participant_(participant),
      transport_(participant_, listenerOptions()),
      resampler_(std::move(starts)) {
  if (!trajectories_jsonl.empty()) trajs_ = std::make_unique<AtomicFile>(trajectories_jsonl);
  if (!recording_log.empty()) log_ = std::make_unique<runtime::RecordingLogWriter>(recording_log);
}

SwarmRecorder::~SwarmRecorder() { stop(); }

void SwarmRecorder::pinParticipantsFrom(std::vector<std::string> participant_files) {
  participant_files_ = std::move(participant_files);
}

void SwarmRecorder::pinNewParticipants() {
  for (std::size_t i = 0; i < participant_files_.size(); ++i) {
    if (participant_files_[i].empty()) continue;
    std::ifstream in(participant_files_[i]);
    std::string hex;
    if (in >> hex && hex.size() == 32) {
      transport_.pinParticipant(static_cast<int>(i), hex);
      participant_files_[i].clear();
    }
  }
}

void SwarmRecorder::observeStates(std::function<void(const DroneStateMsg&, double)> observer) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_observer_ = std::move(observer);
}

void SwarmRecorder::trueClockOffsets(std::vector<double> offsets_s) {
  true_offsets_s_ = std::move(offsets_s);
}

void SwarmRecorder::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { loop(); });
}

void SwarmRecorder::stop() {
  quit_.store(true);
  if (thread_.joinable()) thread_.join();
  if (log_) {
    std::lock_guard<std::mutex> lock(mutex_);
    log_->counters(toJson(counts_, state_latency_, traj_latency_));
    log_->flush();
  }
}

void SwarmRecorder::logAccepted(const std::vector<DroneStateMsg>& states,
                                const std::vector<traj::TrajectoryMsg>& msgs, double now) {
  for (const DroneStateMsg& s : states) {
    log_->state({s.agent_id, s.stamp_s, s.position_m, s.velocity_mps, static_cast<int>(s.status)});
  }
  for (const auto& m : msgs) log_->trajectory(traj::toJson(m));
  if (now >= next_counters_s_) {
    log_->counters(toJson(counts_, state_latency_, traj_latency_));
    next_counters_s_ = now + 1.0;
  }
  log_->flushIfDue(now);
  if (!log_->error().empty() && !log_error_reported_) {
    log_error_reported_ = true;
    fmt::print(stderr, "error: {}\n", log_->error());
  }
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
    if (now >= next_pin_check_s_) {
      pinNewParticipants();
      next_pin_check_s_ = now + 0.1;
    }
    auto states = transport_.pollStates(now);
    auto msgs = admit(transport_.poll(now), now);
    for (const auto& m : msgs) {
      if (trajs_ && trajs_error_.empty()) writeTrajectory(m);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<DroneStateMsg> accepted;  // into the recording log
    for (DroneStateMsg& s : states) {
      if (s.agent_id >= 0 && static_cast<std::size_t>(s.agent_id) < true_offsets_s_.size()) {
        s.stamp_s -= true_offsets_s_[static_cast<std::size_t>(s.agent_id)];
      }
      const swarm::MessageVerdict v = plausibleState(s, now, check_);
      if (v != swarm::MessageVerdict::kAccepted) {
        ++counts_.rejected_by_reason[swarm::toString(v)];
        ++counts_.states_ignored;
        continue;
      }
      if (state_observer_) state_observer_(s, now);
      if (resampler_.add(s.agent_id, s.stamp_s, s.position_m, s.velocity_mps)) {
        ++counts_.states;
        if (log_) accepted.push_back(s);
      } else {
        ++counts_.states_ignored;
      }
      if (s.agent_id >= 0 && static_cast<std::size_t>(s.agent_id) < resampler_.agents()) {
        counts_.last_status[s.agent_id] = s.status;
      }
    }
    counts_.trajectories += msgs.size();
    if (log_) logAccepted(accepted, msgs, now);
    for (auto& m : msgs) {
      if (m.isCommitted()) {
        auto it = counts_.last_committed.find(m.agent_id);
        if (it == counts_.last_committed.end() || it->second.seq < m.seq) {
          counts_.last_committed[m.agent_id] = std::move(m);
        }
      }
    }
    counts_.rejected = transport_.counters().rejected() + transport_.counters().states_rejected;
    counts_.impostor_samples = transport_.counters().impostor_samples;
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
