#include "swarmplan/dds/dds_transport.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "swarmplan/common/check.h"
#include "swarmplan/dds/dds_error.h"
#include "swarmplan/dds/swarm_topics.h"

namespace swarmplan::dds {
namespace {

constexpr std::size_t kRecentCommitted = 16;  // committed seqs remembered per sender

Qos readerQos(Qos qos, const Participant& p) {
  qos.ignoreLocalParticipant().partition(p.subscribePartition());
  return qos;
}

Qos writerQos(Qos qos, const Participant& p) {
  qos.partition(p.publishPartition());
  return qos;
}

DelayOptions stateDelay(DelayOptions delay) {
  delay.seed ^= 0x5DEECE66DULL;  // an independent stream for states
  return delay;
}

DelayOptions clockDelay(DelayOptions delay) {
  delay.seed ^= 0xC10C5ULL;  // and one for clock messages
  return delay;
}

}  // namespace

DdsTransport::DdsTransport(const Participant& participant, const DdsTransportOptions& options)
    : options_(options),
      traj_topic_(participant, swarmplan_msgs_msg_dds__Trajectory__desc, kTrajectoryTopic,
                  trajectoryQos(options.trajectory_depth)),
      committed_topic_(participant, swarmplan_msgs_msg_dds__Trajectory__desc, kCommittedTopic,
                       committedQos()),
      state_topic_(participant, swarmplan_msgs_msg_dds__DroneState__desc, kStateTopic, stateQos()),
      clock_topic_(participant, swarmplan_msgs_msg_dds__ClockSync__desc, kClockTopic, clockQos()),
      traj_writer_(participant, traj_topic_,
                   writerQos(trajectoryQos(options.trajectory_depth), participant)),
      committed_writer_(participant, committed_topic_, writerQos(committedQos(), participant)),
      state_writer_(participant, state_topic_, writerQos(stateQos(), participant)),
      clock_writer_(participant, clock_topic_, writerQos(clockQos(), participant)),
      traj_reader_(participant, traj_topic_,
                   readerQos(trajectoryQos(options.trajectory_depth), participant)),
      committed_reader_(participant, committed_topic_, readerQos(committedQos(), participant)),
      clock_reader_(participant, clock_topic_, readerQos(clockQos(), participant)),
      waitset_(participant),
      traj_queue_(options.delay),
      state_queue_(stateDelay(options.delay)),
      clock_queue_(clockDelay(options.delay)),
      traj_latency_(options.latency_window),
      state_latency_(options.latency_window) {
  SP_CHECK(options.agent_id >= 0 && options.agent_id <= options.limits.max_agent_id,
           "agent id {} not in [0, {}]", options.agent_id, options.limits.max_agent_id);
  if (options.subscribe_states)
    state_reader_.emplace(participant, state_topic_, readerQos(stateQos(), participant));
  if (participant.security().enabled()) senders_.emplace();
  waitset_.attach(traj_reader_.readCondition());
  waitset_.attach(committed_reader_.readCondition());
  waitset_.attach(clock_reader_.readCondition());
  if (state_reader_) waitset_.attach(state_reader_->readCondition());
}

void DdsTransport::publish(TimeS now_s, const traj::TrajectoryMsg& msg) {
  SP_CHECK(std::isfinite(now_s), "publish time must be finite, got {}", now_s);
  SP_CHECK(msg.agent_id == options_.agent_id, "agent {} cannot publish a message of agent {}",
           options_.agent_id, msg.agent_id);
  TrajectorySample sample{};
  encode(msg, &scratch_, &sample);
  dds_return_t ret = traj_writer_.write(&sample);
  if (ret == DDS_RETCODE_OK && msg.isCommitted()) {
    ret = committed_writer_.write(&sample);
  }
  if (ret == DDS_RETCODE_OK) {
    ++counters_.published;
  } else {
    ++counters_.publish_failures;
    counters_.last_error = fmt::format("write of seq {} with {} control points failed: {}", msg.seq,
                                       msg.control_points.size(), retcodeString(ret));
  }
}

void DdsTransport::countRejection(const Rejection& r) {
  switch (r.category) {
    case RejectCategory::kBadId:
      ++counters_.rejected_bad_id;
      break;
    case RejectCategory::kBadKind:
      ++counters_.rejected_bad_kind;
      break;
    case RejectCategory::kBadShape:
      ++counters_.rejected_bad_shape;
      break;
    case RejectCategory::kInvalid:
      ++counters_.rejected_invalid;
      break;
  }
  counters_.last_error = fmt::format("rejected ({}): {}", toString(r.category), r.reason);
}

bool DdsTransport::senderIs(const Reader& reader, const dds_sample_info_t& info,
                            std::int32_t claimed_id, bool state) {
  if (!senders_) return true;
  const std::optional<int> sender = senders_->droneId(reader.handle(), info.publication_handle);
  if (sender && *sender == claimed_id) return true;
  if (state) {
    ++counters_.states_rejected_sender;  // the caller counted it received and rejected
  } else {
    ++counters_.received;
    ++counters_.rejected_sender;
  }
  counters_.last_error =
      sender ? fmt::format("{} claiming agent {} from the identity of drone {}",
                           state ? "state" : "trajectory", claimed_id, *sender)
             : fmt::format("{} claiming agent {} from a writer of no drone's identity",
                           state ? "state" : "trajectory", claimed_id);
  return false;
}

bool DdsTransport::noteClaim(const Reader& reader, const dds_sample_info_t& info,
                             std::int32_t claimed_id) {
  if (claimed_id == options_.agent_id) return true;
  if (const auto pin = pinned_.find(claimed_id); pin != pinned_.end()) {
    const auto p = claims_.participantOf(reader.handle(), info.publication_handle);
    if (!p || guidHex(*p) != pin->second) {
      ++counters_.impostor_samples;
      return false;
    }
  }
  if (claims_.observe(reader.handle(), info.publication_handle, claimed_id)) {
    ++counters_.contested_ids;
    contested_.push_back(claimed_id);
    counters_.last_error =
        fmt::format("two participants claim agent {}, taking turns", claimed_id);
  }
  return true;
}

bool DdsTransport::firstCommittedCopy(int agent, std::uint64_t seq) {
  std::deque<std::uint64_t>& recent = recent_committed_[agent];
  if (std::find(recent.begin(), recent.end(), seq) != recent.end()) return false;
  recent.push_back(seq);
  if (recent.size() > kRecentCommitted) recent.pop_front();
  return true;
}

void DdsTransport::receive(const TrajectorySample& sample, TimeS now_s, bool from_committed_topic) {
  ++counters_.received;
  if (const auto rejection = decode(sample, options_.limits, &decoded_)) {
    countRejection(*rejection);
    return;
  }
  if (decoded_.agent_id == options_.agent_id) {
    ++counters_.own_id;
    return;
  }
  if (from_committed_topic && !decoded_.isCommitted()) {
    countRejection({RejectCategory::kBadKind, "a `new` message on the committed topic"});
    return;
  }
  if (decoded_.isCommitted() &&
      !firstCommittedCopy(decoded_.agent_id, decoded_.seq)) {
    ++counters_.duplicates;
    return;
  }
  ++counters_.accepted;
  traj_latency_.add(now_s - decoded_.stamp_s);
  traj_queue_.push(decoded_.agent_id, now_s, decoded_);
}

std::vector<traj::TrajectoryMsg> DdsTransport::poll(TimeS now_s) {
  SP_CHECK(std::isfinite(now_s), "poll time must be finite, got {}", now_s);
  // History of late joins first: it is older than what the live topic carries.
  committed_reader_.takeEach<TrajectorySample>(
      [&](const TrajectorySample& s, const dds_sample_info_t& info) {
        if (!senderIs(committed_reader_, info, s.agent_id, false)) return;
        if (noteClaim(committed_reader_, info, s.agent_id)) receive(s, now_s, true);
      });
  traj_reader_.takeEach<TrajectorySample>(
      [&](const TrajectorySample& s, const dds_sample_info_t& info) {
        if (!senderIs(traj_reader_, info, s.agent_id, false)) return;
        if (noteClaim(traj_reader_, info, s.agent_id)) receive(s, now_s, false);
      });
  return traj_queue_.popDue(now_s);
}

void DdsTransport::publishState(TimeS now_s, const DroneStateMsg& state) {
  SP_CHECK(std::isfinite(now_s), "publish time must be finite, got {}", now_s);
  SP_CHECK(state.agent_id == options_.agent_id, "agent {} cannot publish the state of agent {}",
           options_.agent_id, state.agent_id);
  DroneStateSample sample{};
  encode(state, &sample);
  const dds_return_t ret = state_writer_.write(&sample);
  if (ret == DDS_RETCODE_OK) {
    ++counters_.states_published;
  } else {
    ++counters_.publish_failures;
    counters_.last_error = fmt::format("write of state failed: {}", retcodeString(ret));
  }
}

std::vector<DroneStateMsg> DdsTransport::pollStates(TimeS now_s) {
  SP_CHECK(std::isfinite(now_s), "poll time must be finite, got {}", now_s);
  SP_CHECK(state_reader_.has_value(), "agent {} did not subscribe to states", options_.agent_id);
  DroneStateMsg decoded;
  state_reader_->takeEach<DroneStateSample>([&](const DroneStateSample& s,
                                                const dds_sample_info_t& info) {
    ++counters_.states_received;
    if (!senderIs(*state_reader_, info, s.agent_id, true)) {
      ++counters_.states_rejected;
      return;
    }
    if (!noteClaim(*state_reader_, info, s.agent_id)) {
      ++counters_.states_rejected;
      return;
    }
    if (const auto rejection = decode(s, options_.limits, &decoded)) {
      ++counters_.states_rejected;
      counters_.last_error =
          fmt::format("state rejected ({}): {}", toString(rejection->category), rejection->reason);
      return;
    }
    if (decoded.agent_id == options_.agent_id) return;
    ++counters_.states_accepted;
    state_latency_.add(now_s - decoded.stamp_s);
    state_queue_.push(decoded.agent_id, now_s, decoded);
  });
  return state_queue_.popDue(now_s);
}

void DdsTransport::publishClock(const swarm::ClockMsg& msg) {
  SP_CHECK(msg.from == options_.agent_id, "agent {} cannot publish a clock message of agent {}",
           options_.agent_id, msg.from);
  ClockSample sample{};
  encode(msg, &sample);
  const dds_return_t ret = clock_writer_.write(&sample);
  if (ret == DDS_RETCODE_OK) {
    ++counters_.clock_published;
  } else {
    ++counters_.publish_failures;
    counters_.last_error = fmt::format("write of clock message failed: {}", retcodeString(ret));
  }
}

std::vector<swarm::ClockMsg> DdsTransport::pollClock(TimeS now_s) {
  return pollClock([now_s] { return now_s; }, &now_s);
}

std::vector<swarm::ClockMsg> DdsTransport::pollClock(const std::function<double()>& clock,
                                                     TimeS* now_s) {
  std::vector<swarm::ClockMsg> taken;
  swarm::ClockMsg decoded;
  clock_reader_.takeEach<ClockSample>([&](const ClockSample& s, const dds_sample_info_t& info) {
    ++counters_.clock_received;
    if (!senders_ || senderIs(clock_reader_, info, s.agent_id, true)) {
      if (const auto rejection = decode(s, options_.limits, &decoded)) {
        ++counters_.clock_rejected;
        counters_.last_error = fmt::format("clock message rejected ({}): {}",
                                           toString(rejection->category), rejection->reason);
        return;
      }
      if (decoded.from == options_.agent_id) return;
      taken.push_back(decoded);
    } else {
      ++counters_.clock_rejected;  // (senderIs counted it with the states' rejected senders)
    }
  });
  *now_s = clock();  // after the take
  SP_CHECK(std::isfinite(*now_s), "poll time must be finite, got {}", *now_s);
  for (auto& m : taken) clock_queue_.push(m.from, *now_s, std::move(m));
  return clock_queue_.popDue(*now_s);
}

bool DdsTransport::waitForData(double timeout_s) const { return waitset_.wait(timeout_s); }

std::optional<TimeS> DdsTransport::nextReleaseS() const {
  std::optional<TimeS> next;
  for (const auto t : {traj_queue_.nextReleaseS(), state_queue_.nextReleaseS(),
                       clock_queue_.nextReleaseS()}) {
    if (t && (!next || *t < *next)) next = t;
  }
  return next;
}

}  // namespace swarmplan::dds
