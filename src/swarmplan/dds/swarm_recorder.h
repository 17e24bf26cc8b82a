// The launcher's recorder: a listener on the swarm's topics (its own participant, an id no drone
// has, it never publishes). On its own thread it takes every DroneState into a StateResampler
// (states.csv later) and appends every trajectory message to trajectories.jsonl as it arrives,
// like the simulator's recorder does on publication.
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
#include "swarmplan/runtime/state_resampler.h"

namespace swarmplan::dds {

struct RecorderCounts {
  std::uint64_t states = 0;                           ///< states accepted into the resampler
  std::uint64_t states_ignored = 0;                   ///< out of order, duplicates, unknown drones
  std::uint64_t trajectories = 0;                     ///< messages written to trajectories.jsonl
  std::uint64_t rejected = 0;                         ///< samples the transport rejected
  std::map<int, DroneStateMsg::Status> last_status;   ///< per drone
  std::map<int, traj::TrajectoryMsg> last_committed;  ///< per drone
};

class SwarmRecorder {
 public:
  /// clock: the runtime time of the run (the drones' stamps use the same base).
  SwarmRecorder(const ParticipantOptions& participant, std::vector<Vec3> starts,
                const std::string& trajectories_jsonl, std::function<double()> clock);
  ~SwarmRecorder();  ///< stops the thread

  void start();
  void stop();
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
  void writeTrajectory(const traj::TrajectoryMsg& m);

  std::function<double()> clock_;
  Participant participant_;
  DdsTransport transport_;
  std::unique_ptr<AtomicFile> trajs_;  ///< trajectories.jsonl, written by the thread
  std::string trajs_error_;            ///< the first write error, by the thread
  mutable std::mutex mutex_;
  runtime::StateResampler resampler_;
  RecorderCounts counts_;
  LatencySummary state_latency_;
  LatencySummary traj_latency_;
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace swarmplan::dds
