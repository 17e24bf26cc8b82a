// The launcher's view of PX4 vehicles (`swarmplan launch --vehicle px4`, docs/px4.md): every
// instance's vehicle_odometry, placed in the world at its drone's start (runtime/px4_frame.h),
// stamped on receipt with the launcher's clock, and the swarm's DroneState statuses to know when
// each drone was in the swarm's flight (from its first `flying` state on). On its own thread.
// states.csv of a PX4 run comes from here: collisions and clearance are PX4's positions, also
// for a drone whose agent died (PX4 holds it). Each vehicle's local frame is placed by its
// agent's first `flying` state and the odometry beside it.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "swarmplan/dds/participant.h"
#include "swarmplan/dds/px4_link.h"
#include "swarmplan/dds/drone_state_msg.h"
#include "swarmplan/runtime/px4_frame.h"
#include "swarmplan/runtime/state_resampler.h"

namespace swarmplan::dds {

class Px4Recorder {
 public:
  /// One PX4 per start (instance i for drone i). Creates its own participant (throws DdsError).
  Px4Recorder(const ParticipantOptions& participant, std::vector<Vec3> starts,
              std::function<double()> clock);
  ~Px4Recorder();
  Px4Recorder(const Px4Recorder&) = delete;
  Px4Recorder& operator=(const Px4Recorder&) = delete;

  void start();
  void stop();
  /// A DroneState the swarm recorder accepted (the swarm's topics may be on another, secured
  /// domain): a drone's first `flying` one places its frame (thread-safe).
  void onSwarmState(const DroneStateMsg& st, double now);
  /// The odometry of drone i from its first `flying` state until land_start_s[i] (< 0: to the
  /// end) on a resampler; before that a drone rests at its start.
  [[nodiscard]] runtime::StateResampler flight(const std::vector<double>& land_start_s) const;
  /// When the last drone's first `flying` state arrived (all fly since), < 0: not yet.
  [[nodiscard]] double allFlyingSinceS() const;
  /// Odometry samples received per drone.
  [[nodiscard]] std::vector<std::size_t> samples() const;

 private:
  struct Sample {  // as PX4 sent it: local NED
    double t_s;
    Vec3 p, v;
  };
  void run();

  std::vector<Vec3> starts_;
  std::function<double()> clock_;
  Participant participant_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  mutable std::mutex mutex_;
  std::vector<std::vector<Sample>> odometry_;                  // guarded by mutex_
  std::vector<std::optional<runtime::Px4LocalFrame>> frames_;  // from the first odometry
  std::vector<double> first_flying_s_;                         // guarded by mutex_, < 0: not yet
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace swarmplan::dds
