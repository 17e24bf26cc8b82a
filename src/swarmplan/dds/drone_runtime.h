// One drone as its own process in real time (`swarmplan agent`): the same Agent state machine as
// the simulator, the simulated vehicle in the loop (software in the loop) and Cyclone DDS
// between the drones.
//
// Threads:
//  - planning (the caller's thread) owns the Agent, the Planner and the DdsTransport: it polls
//    DDS, steps the Agent with the wall clock (planning runs synchronously inside step()),
//    publishes what the Agent publishes and hands each new committed trajectory to the control
//    thread under a mutex (a shared_ptr swap, so control never waits for planning);
//  - control (drone_control.h) integrates the vehicle at the scenario's control rate tracking
//    the latest committed trajectory and publishes the DroneState at state_rate_hz on its own
//    writer.
//
// Time: runtime time = wallClockS() - epoch_s, one base for every drone of a run (the launcher
// passes its epoch; across hosts the clocks must be synchronized). Trajectory stamps are set
// when a message is handed to DDS, so the measured latency is the transport's.
//
// Ends when the drone reached its goal and stayed at rest (then lingers so the others still see
// its committed trajectory and its state), on timeout, or on SIGINT/SIGTERM
// (runtime::stopRequested()).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "swarmplan/config/scenario.h"
#include "swarmplan/dds/participant.h"
#include "swarmplan/dds/px4_control.h"

namespace swarmplan::dds {

struct DroneRuntimeOptions {
  int id = 0;
  ParticipantOptions participant;
  double epoch_s = 0.0;            ///< runtime time = wallClockS() - epoch_s
  double clock_offset_ms = 0.0;    ///< injected offset already in epoch_s (reported only)
  /// Written at start with this drone's participant GUID (guidHex), for the launcher to pin the
  /// drone's id to it ("": not written).
  std::string participant_file;
  double timeout_s = 120.0;        ///< wall seconds from start until the drone gives up
  double linger_s = 1.0;           ///< stay after reaching the goal
  double state_rate_hz = 100.0;    ///< DroneState publication rate (>= 20)
  double peer_timeout_s = 1.0;     ///< state silence after which a peer counts as lost
  double wait_peers_s = 3.0;       ///< wait (at most) for every other drone's state before flying
  double plan_budget_s = 0.1;      ///< planning time reserved when choosing point A (Alg. 3)
  double at_rest_speed_mps = 0.1;  ///< "at rest" at the goal below this speed
  bool verbose = true;             ///< progress and peer-lost lines on stderr
  /// Fly a PX4 autopilot over uXRCE-DDS instead of the simulated vehicle (docs/px4.md): the
  /// drone's radius is widened by px4->tracking_bound_m for planning and what it broadcasts,
  /// it waits for the vehicle to hold at its start, lands once every peer it heard finished,
  /// and a lost peer is held where it was last heard (runtime/lost_peer_hold.h).
  std::optional<Px4ControlSpec> px4;
  double px4_hold_margin_m = 0.5;      ///< added to a lost PX4 peer's radius (its hold's drift)
  double px4_ready_timeout_s = 120.0;  ///< PX4 found, armed and at the start by then
};

/// Throws config::ConfigError for what the DDS runtime cannot fly as configured: a scenario with
/// perception enabled (the drone plans on the ground-truth maps only; use `swarmplan sim`).
void requireDdsSupport(const config::Scenario& s);

/// Runs the drone until it ends (see above), in stages: setupDrone (maps, planner, Agent options
/// from setup/, DDS endpoints) -> waitForPeers -> flyLoop (planning steps on this thread, the
/// control thread beside it) -> finishCounters. Returns its counters (setup::toJson of its
/// AgentStats plus rejected messages, latency, CPU time, exit reason ...). Throws ConfigError
/// (requireDdsSupport), DdsError on DDS setup failure, UsageError / std::out_of_range for a bad
/// id.
nlohmann::json runDrone(const config::Scenario& s, const DroneRuntimeOptions& options);

}  // namespace swarmplan::dds
