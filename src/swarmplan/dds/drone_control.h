// The control thread of the real-time drone (`swarmplan agent`, drone_runtime.h): the simulated
// vehicle integrated at the scenario's control rate, tracking the latest committed trajectory
// the planning thread handed over, and its DroneState published at the state rate on the
// thread's own writer.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "swarmplan/dds/clock.h"
#include "swarmplan/dds/drone_state_msg.h"
#include "swarmplan/dds/participant.h"
#include "swarmplan/dds/topic.h"
#include "swarmplan/dds/writer.h"
#include "swarmplan/sim/vehicle_simulator.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::dds {

/// Runtime time: the wall clock from the run's epoch (one base for every drone of a run).
struct RuntimeClock {
  double epoch_s = 0.0;
  double operator()() const { return wallClockS() - epoch_s; }
};

/// The control thread's own writer of rt/swarmplan/state (DdsTransport is single-threaded).
class StateWriter {
 public:
  explicit StateWriter(const Participant& p);
  bool write(const DroneStateMsg& m);

 private:
  Topic topic_;
  Writer writer_;
};

/// What the planning thread and the control thread share.
struct ControlShared {
  std::mutex mutex;
  std::shared_ptr<const traj::UniformBspline> reference;  // guarded by mutex
  std::atomic<bool> quit{false};
  std::atomic<bool> agent_done{false};      // committed trajectory ends at the goal
  std::atomic<bool> failed{false};          // set when the drone gives up (timeout, signal)
  std::atomic<double> at_goal_since{-1.0};  // runtime time the vehicle came to rest at the goal
  std::atomic<std::uint64_t> states_published{0};
  std::atomic<std::uint64_t> state_write_failures{0};
  // A vehicle that must get ready first (PX4: connect, arm, climb to the start).
  std::atomic<bool> vehicle_ready{true};       // at the start, tracking the reference
  std::atomic<bool> vehicle_failed{false};     // vehicle_error says why (guarded by mutex)
  std::atomic<bool> tracking_exceeded{false};  // set by control, cleared by planning
  std::atomic<double> tracking_error_m{0.0};   // the error that set it
  std::string vehicle_error;                   // guarded by mutex
  Vec3 ready_position = Vec3::Zero();          // guarded by mutex: measured when ready
};

/// What the control thread is given (read only).
struct ControlSpec {
  int id = 0;
  Vec3 start = Vec3::Zero();
  Vec3 goal = Vec3::Zero();
  sim::VehicleParams vehicle;
  double start_s = 0.0;  ///< runtime time the vehicle starts at
  double control_rate_hz = 100.0;
  double state_rate_hz = 100.0;
  double goal_tolerance_m = 0.3;
  double at_rest_speed_mps = 0.1;
  RuntimeClock clock;
};

/// The control thread's figures once it stopped.
struct ControlResult {
  double jerk_integral = 0.0;
  double max_tracking_error = 0.0;
  double p99_tracking_error = 0.0;
  std::size_t tracking_samples = 0;
  double land_start_s = -1.0;             ///< PX4: runtime time the landing began (< 0: none)
  double tracking_lag_s = -1.0;           ///< PX4: runtime::TrackingLag (< 0: not measured)
  std::vector<double> ack_round_trips_s;  ///< PX4: vehicle_command -> ack
  double max_lag_s = 0.0;
  Vec3 final_position = Vec3::Zero();
};

/// Runs the control loop on its own thread until finish() or destruction (also on exceptions):
/// tracks shared.reference, sets shared.at_goal_since while at rest at the goal (with
/// shared.agent_done), publishes the state (done at the goal, else flying) and a last one when
/// it stops (stopped when it failed).
class ControlThread {
 public:
  ControlThread(const ControlSpec& spec, StateWriter& writer, ControlShared& shared);
  ~ControlThread();
  ControlThread(const ControlThread&) = delete;
  ControlThread& operator=(const ControlThread&) = delete;

  /// Stops the loop (its last state says stopped when `failed`) and returns its figures.
  ControlResult finish(bool failed);

 private:
  ControlShared& shared_;
  ControlResult result_;
  std::thread thread_;
};

}  // namespace swarmplan::dds
