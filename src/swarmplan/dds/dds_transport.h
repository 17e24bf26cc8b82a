// The real counterpart of comm::SimEndpoint: one drone's Transport<TrajectoryMsg> over Cyclone
// DDS, plus its DroneState stream. Topics and QoS: swarm_topics.h.
//
// - publish() writes every message on rt/swarmplan/trajectory and committed ones also on the
//   transient-local rt/swarmplan/committed, so a late joiner receives each drone's last
//   committed trajectory; the second copy a live receiver gets is dropped (counted as a
//   duplicate).
// - poll(now) takes what DDS has delivered, validates every sample (NaN/Inf, ids outside
//   [0, max_agent_id], kind, shape, degree, dt, radius: rejected and counted, never a crash),
//   records the one-way latency now - stamp, then holds each message in the delay-injection
//   queue (DelayOptions; none by default) and returns those released by now, oldest first.
// - A participant never receives its own writes (ignore-local); use one participant per agent.
// - On a secured participant (ParticipantOptions::security) the writers use its identity's
//   partition, the readers drone_*, and a sample whose agent_id is not its writer's drone is
//   rejected (rejected_sender): a drone can publish only as itself.
// - Clock-free like every Transport: the caller passes now_s. Latency figures are meaningful
//   when stamps and now_s come from one clock (wallClockS() or, on one host, steadyClockS()).
// - Setup throws DdsError; publish/poll never throw on network input or write failures (they are
//   counted; misuse such as publishing another agent's message throws UsageError).
// Not thread-safe: call from one thread (waitForData may block that thread).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "swarmplan/comm/transport.h"
#include "swarmplan/dds/delay_queue.h"
#include "swarmplan/dds/drone_state_msg.h"
#include "swarmplan/dds/latency_stats.h"
#include "swarmplan/dds/message_codec.h"
#include "swarmplan/dds/participant.h"
#include "swarmplan/dds/reader.h"
#include "swarmplan/dds/security.h"
#include "swarmplan/dds/topic.h"
#include "swarmplan/dds/wait_set.h"
#include "swarmplan/dds/writer_claims.h"
#include "swarmplan/dds/writer.h"
#include "swarmplan/traj/trajectory_msg.h"

namespace swarmplan::dds {

struct DdsTransportOptions {
  /// This drone's id: publish() checks it, received samples carrying it are dropped.
  int agent_id = 0;
  DecodeLimits limits;
  /// Keep-last depth per sender of the trajectory topic (writer and reader).
  int trajectory_depth = 8;
  /// Injected delay of received trajectories and states (experiments); none by default.
  DelayOptions delay;
  /// Subscribe to rt/swarmplan/state (pollStates() must then be called, or waitForData() keeps
  /// waking up for the unread states).
  bool subscribe_states = true;
  /// Latency samples kept for the quantiles.
  std::size_t latency_window = 4096;
};

struct DdsTransportCounters {
  std::uint64_t published = 0;         ///< trajectory messages written
  std::uint64_t publish_failures = 0;  ///< dds_write failed (last_error says why)
  std::uint64_t received = 0;          ///< trajectory samples taken from DDS
  std::uint64_t accepted = 0;          ///< ... that passed validation (before delay injection)
  std::uint64_t rejected_bad_id = 0;
  std::uint64_t rejected_bad_kind = 0;
  std::uint64_t rejected_bad_shape = 0;
  std::uint64_t rejected_invalid = 0;
  std::uint64_t own_id = 0;      ///< samples carrying this agent's id (a second process with it?)
  std::uint64_t duplicates = 0;  ///< second copies of committed messages
  std::uint64_t states_published = 0;
  std::uint64_t states_received = 0;
  std::uint64_t states_accepted = 0;
  std::uint64_t states_rejected = 0;
  std::uint64_t clock_published = 0;
  std::uint64_t clock_received = 0;
  std::uint64_t clock_rejected = 0;  ///< bad id or kind, or a sender that is not its identity
  /// Secured runs (security.h): samples whose agent_id is not the drone their writer's
  /// authenticated partition names (an identity publishing as another drone), or whose writer
  /// is unknown. Trajectories count in rejected(), states in states_rejected too.
  std::uint64_t rejected_sender = 0;
  std::uint64_t states_rejected_sender = 0;
  /// Drone ids two participants claimed at once, taking turns (writer_claims.h).
  std::uint64_t contested_ids = 0;
  /// Samples claiming a pinned drone from another participant (pinParticipant), dropped.
  std::uint64_t impostor_samples = 0;
  std::string last_error;  ///< last rejection or write failure, for logs

  [[nodiscard]] std::uint64_t rejected() const {
    return rejected_bad_id + rejected_bad_kind + rejected_bad_shape + rejected_invalid +
           rejected_sender;
  }
};

class DdsTransport final : public comm::Transport<traj::TrajectoryMsg> {
 public:
  /// Creates the topics, writers and readers on `participant`, which must outlive this.
  /// Throws DdsError on setup failure.
  DdsTransport(const Participant& participant, const DdsTransportOptions& options);

  /// Writes msg (agent_id must be this agent's). now_s: the caller's clock, checked finite.
  void publish(TimeS now_s, const traj::TrajectoryMsg& msg) override;
  /// Validated messages of other agents released by now_s, oldest first.
  std::vector<traj::TrajectoryMsg> poll(TimeS now_s) override;

  void publishState(TimeS now_s, const DroneStateMsg& state);
  std::vector<DroneStateMsg> pollStates(TimeS now_s);
  /// Clock pings and pongs on rt/swarmplan/clock (swarm/clock_sync.h): written as they are;
  /// received ones with a bad id or kind are rejected and counted (clock_rejected), the rest
  /// held in the delay injection like trajectories and handed over when released. The stamps
  /// are judged by the drone's ClockSync.
  void publishClock(const swarm::ClockMsg& msg);
  std::vector<swarm::ClockMsg> pollClock(TimeS now_s);
  /// pollClock on a time read from `clock` after the take (returned in *now_s): every message
  /// taken arrived before it, so each is held at least the injected delay after its arrival
  /// and released no earlier (what the clock bound's d_min assumes; swarm/clock_sync.h).
  std::vector<swarm::ClockMsg> pollClock(const std::function<double()>& clock, TimeS* now_s);

  /// Blocks until some sample is waiting in DDS (not in the delay queue) or timeout_s passes.
  bool waitForData(double timeout_s) const;
  /// When the next held message is released by the delay queue, if any.
  [[nodiscard]] std::optional<TimeS> nextReleaseS() const;

  /// Readers matched by the trajectory writer / writers matched by the trajectory reader: the
  /// other agents discovered so far (other participants only, own ones are ignored).
  [[nodiscard]] std::size_t matchedReaders() const { return traj_writer_.matchedReaders(); }
  [[nodiscard]] std::size_t matchedWriters() const { return traj_reader_.matchedWriters(); }

  [[nodiscard]] const DdsTransportCounters& counters() const { return counters_; }
  /// From now on only participant `guid_hex` (guidHex) speaks for drone `id`: samples claiming
  /// it from any other are dropped and counted (impostor_samples). The launcher pins each drone
  /// to the participant its agent process reported.
  void pinParticipant(int id, const std::string& guid_hex) { pinned_[id] = guid_hex; }
  /// The drone ids found contested (two participants claiming each) since the last call.
  std::vector<int> takeContested() { return std::exchange(contested_, {}); }
  /// now_s - stamp_s of accepted trajectory messages at the poll that took them from DDS.
  [[nodiscard]] LatencySummary trajectoryLatency() const { return traj_latency_.summary(); }
  [[nodiscard]] LatencySummary stateLatency() const { return state_latency_.summary(); }
  [[nodiscard]] const DdsTransportOptions& options() const { return options_; }

 private:
  void receive(const TrajectorySample& sample, TimeS now_s, bool from_committed_topic);
  void countRejection(const Rejection& r);
  /// Secured: false (counted) when the sample's writer is not drone claimed_id's identity.
  bool senderIs(const Reader& reader, const dds_sample_info_t& info, std::int32_t claimed_id,
                bool state);
  /// Records which participant claimed `claimed_id` (contested ids: takeContested()); false
  /// (counted) when the id is pinned to another participant.
  bool noteClaim(const Reader& reader, const dds_sample_info_t& info, std::int32_t claimed_id);
  /// True (and remembered) the first time a committed (agent, seq) is seen.
  bool firstCommittedCopy(int agent, std::uint64_t seq);

  DdsTransportOptions options_;
  Topic traj_topic_;
  Topic committed_topic_;
  Topic state_topic_;
  Topic clock_topic_;
  Writer traj_writer_;
  Writer committed_writer_;
  Writer state_writer_;
  Writer clock_writer_;
  Reader traj_reader_;
  Reader committed_reader_;
  std::optional<Reader> state_reader_;
  Reader clock_reader_;
  WaitSet waitset_;

  std::vector<double> scratch_;                                // encode buffer, reused
  traj::TrajectoryMsg decoded_;                                // decode buffer, reused
  std::map<int, std::deque<std::uint64_t>> recent_committed_;  // per sender, bounded
  DelayQueue<traj::TrajectoryMsg> traj_queue_;
  DelayQueue<DroneStateMsg> state_queue_;
  DelayQueue<swarm::ClockMsg> clock_queue_;
  LatencyStats traj_latency_;
  LatencyStats state_latency_;
  DdsTransportCounters counters_;
  std::optional<SenderIdentity> senders_;  // secured participants only
  WriterClaims claims_;
  std::vector<int> contested_;
  std::map<int, std::string> pinned_;
};

}  // namespace swarmplan::dds
