// The control thread of a drone flown by a PX4 autopilot (`swarmplan agent --vehicle px4`,
// docs/px4.md): instead of integrating the simulated vehicle it runs PX4's offboard sequence
// (runtime/px4_offboard.h) over the uXRCE-DDS bridge (px4_link.h) and, once the vehicle holds at
// its start, streams offboard_control_mode + trajectory_setpoint sampled from the latest
// committed trajectory at setpoint_rate_hz. The DroneState it publishes is PX4's odometry in the
// world frame (idle until the vehicle is at its start). It measures the tracking error
// ||x_odometry - x_committed|| at each setpoint and raises shared.tracking_exceeded when it
// passes tracking_bound_m. On finish() it lands the vehicle and waits until PX4 disarmed.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "swarmplan/dds/drone_control.h"
#include "swarmplan/runtime/px4_offboard.h"

namespace swarmplan::dds {

struct Px4ControlSpec {
  int instance = 0;  ///< PX4 instance: topics rt/px4_N/fmu/..., MAV_SYS_ID N + 1
  std::string ns;    ///< topic namespace override (PX4_UXRCE_DDS_NS), "" = by instance
  /// DDS domain of PX4's bridge (its UXRCE_DDS_DOM_ID), -1: the swarm's (px4_link.h's
  /// defaultPx4Domain; a secured swarm needs another).
  int domain = -1;
  double setpoint_rate_hz = 50.0;
  double tracking_bound_m = 0.6;  ///< the error the safety margin allows (docs/px4.md)
  /// The setpoint is the committed trajectory this far ahead of now (PX4's position loop lags
  /// its setpoint; the error is measured against the trajectory at now).
  double setpoint_lead_s = 0.0;
  double at_rest_speed_mps = 0.25;  ///< "at rest" at the goal (PX4's hover is not still)
  double ground_z = 0.0;  ///< the vehicle's local frame origin lies at (start.x, start.y, ground_z)
  runtime::Px4SequenceOptions sequence;
};

/// Waits until the vehicle holds at its start (nullopt), or returns why it will not: its error
/// (shared.vehicle_error), a stop signal, or ready_timeout_s passing.
std::optional<std::string> waitForVehicle(ControlShared& shared, double ready_timeout_s,
                                          const RuntimeClock& clock);

/// The PX4 figures of a drone's counters: tracking_error_m {max, p99, samples, bound},
/// tracking_lag_ms, command_ack_ms, land_start_s, px4_instance, vehicle_error.
void addPx4Counters(const Px4ControlSpec& px4, const ControlResult& r, ControlShared& shared,
                    nlohmann::json* j);

class Px4ControlThread {
 public:
  /// Creates the PX4 endpoints on `participant` (throws DdsError) and starts the thread.
  Px4ControlThread(const ControlSpec& spec, const Px4ControlSpec& px4,
                   const Participant& participant, StateWriter& writer, ControlShared& shared);
  ~Px4ControlThread();
  Px4ControlThread(const Px4ControlThread&) = delete;
  Px4ControlThread& operator=(const Px4ControlThread&) = delete;

  /// Lands the vehicle (waits for PX4 to disarm, bounded) and returns the figures.
  ControlResult finish(bool failed);

 private:
  ControlShared& shared_;
  ControlResult result_;
  std::thread thread_;
};

}  // namespace swarmplan::dds
