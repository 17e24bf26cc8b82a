// The launcher's recorder: a listener on the swarm's topics (its own participant, an id no drone
// has, it never publishes). On its own thread it takes every DroneState into a StateResampler
// (states.csv later) and appends every trajectory message to trajectories.jsonl as it arrives,
// like the simulator's recorder does on publication. Only what a drone would accept counts: a
// trajectory must pass swarm::checkMessage and the per-sender order (message_check.h), a state
// plausibleState (roster id, map bounds plus margin, speed, stamp window); the rest is counted by
// reason and ignored, so a spoofed DroneState or trajectory from outside the roster, or an
// implausible one, cannot falsify launch's summary. With a recording log (runtime/recording_log.h)
// every accepted state and trajectory is also appended there as it arrives (flushed every 0.2 s,
// with the counters every second), so a launcher that dies leaves the flight on disk.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "swarmplan/common/atomic_file.h"
#include "swarmplan/dds/dds_transport.h"
#include "swarmplan/dds/participant.h"
#include "swarmplan/runtime/recording_log.h"
#include "swarmplan/runtime/state_resampler.h"
#include "swarmplan/swarm/message_check.h"

namespace swarmplan::dds {

struct RecorderCounts {
  std::uint64_t states = 0;                           ///< states accepted into the resampler
  std::uint64_t states_ignored = 0;                   ///< out of order, duplicates, unknown drones
  /// Samples claiming a drone from another participant than its agent's (dropped).
  std::uint64_t impostor_samples = 0;
  std::uint64_t trajectories = 0;                     ///< messages written to trajectories.jsonl
  std::uint64_t rejected = 0;                         ///< samples the transport rejected
  std::map<int, DroneStateMsg::Status> last_status;   ///< per drone
  std::map<int, traj::TrajectoryMsg> last_committed;  ///< per drone
  /// Trajectories and states the recorder ignored, by swarm::MessageVerdict name.
  std::map<std::string, int> rejected_by_reason;
};

/// The counters as the recording log keeps them (and recordedCounts reads them back).
nlohmann::json toJson(const RecorderCounts& c, const LatencySummary& states,
                      const LatencySummary& trajectories);
/// Counters and latencies from toJson's form; missing fields stay zero.
void fromJson(const nlohmann::json& j, RecorderCounts* c, LatencySummary* states,
              LatencySummary* trajectories);

/// A received DroneState against the roster, the bounds (plus margin), v_max times the
/// tolerance and the stamp window of `check`. Pure.
swarm::MessageVerdict plausibleState(const DroneStateMsg& state, double now,
                                     const swarm::MessageCheckOptions& check);

class SwarmRecorder {
 public:
  /// clock: the runtime time of the run (the drones' stamps use the same base). check: what is
  /// accepted (setup::messageCheckOptions of the scenario; the default accepts any id).
  /// recording_log: the write-ahead log's path ("": none); throws IoError when it cannot be made.
  SwarmRecorder(const ParticipantOptions& participant, std::vector<Vec3> starts,
                const std::string& trajectories_jsonl, std::function<double()> clock,
                swarm::MessageCheckOptions check = {}, const std::string& recording_log = {});
  ~SwarmRecorder();  ///< stops the thread

  /// Drone i's participant will be written to participant_files[i] by its agent (the agents'
  /// --out + ".participant"): once a file appears, only that participant speaks for drone i in
  /// the recording (DdsTransport::pinParticipant). Call before start().
  void pinParticipantsFrom(std::vector<std::string> participant_files);
  /// Called on the recorder's thread with every state it accepts (the PX4 recorder places its
  /// frames by them); set it at any time.
  void observeStates(std::function<void(const DroneStateMsg&, double)> observer);
  /// The clock offsets injected into the drones (agent --clock-offset-ms, by drone id, s): the
  /// recorder is the ground truth, so drone i's states are placed at their stamps less
  /// offsets_s[i] (else a drone whose clock runs ahead would be recorded late, and the recorded
  /// distances would be wrong). Call before start().
  void trueClockOffsets(std::vector<double> offsets_s);
  void start();
  void stop();  ///< joins the thread; the recording log then holds everything (flushed)
  /// stop(), then moves trajectories.jsonl into place; throws IoError when a write failed (the
  /// failure was also printed when it happened). Without it the file is not left behind.
  void commitTrajectories();

  /// Copies under the lock (call after stop() for the final figures, or any time for progress).
  [[nodiscard]] runtime::StateResampler states() const;
  [[nodiscard]] RecorderCounts counts() const;
  [[nodiscard]] LatencySummary stateLatency() const;
  [[nodiscard]] LatencySummary trajectoryLatency() const;

 private:
  void loop();
  /// Pins every drone whose participant file appeared (loop thread).
  void pinNewParticipants();
  void writeTrajectory(const traj::TrajectoryMsg& m);
  /// Appends the accepted states and trajectories (and, once a second, the counters) to the
  /// recording log; flushes when due.
  void logAccepted(const std::vector<DroneStateMsg>& states,
                   const std::vector<traj::TrajectoryMsg>& msgs, double now);
  /// Messages that pass the checks (and the per-sender order); the rest counted.
  std::vector<traj::TrajectoryMsg> admit(std::vector<traj::TrajectoryMsg> msgs, double now);

  std::function<double()> clock_;
  swarm::MessageCheckOptions check_;
  std::map<int, swarm::SenderRecord> senders_;  // loop thread only
  std::vector<std::string> participant_files_;  // by drone id; "" once pinned (loop thread)
  std::vector<double> true_offsets_s_;          // by drone id (set before start)
  double next_pin_check_s_ = 0.0;
  Participant participant_;
  DdsTransport transport_;
  std::unique_ptr<AtomicFile> trajs_;  ///< trajectories.jsonl, written by the thread
  std::unique_ptr<runtime::RecordingLogWriter> log_;  ///< written by the thread
  double next_counters_s_ = 0.0;
  bool log_error_reported_ = false;
  std::string trajs_error_;            ///< the first write error, by the thread
  mutable std::mutex mutex_;
  runtime::StateResampler resampler_;
  RecorderCounts counts_;
  LatencySummary state_latency_;
  LatencySummary traj_latency_;
  std::function<void(const DroneStateMsg&, double)> state_observer_;  // guarded by mutex_
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace swarmplan::dds
