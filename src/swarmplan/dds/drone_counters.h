// Stage 4 of a real-time drone's run (drone_runtime.cc): how its flight ended and the counters
// it writes then (the agent JSON: outcome and exit code, times, transport, latency, liveness,
// tracking).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swarmplan/dds/dds_transport.h"
#include "swarmplan/dds/drone_control.h"
#include "swarmplan/dds/drone_runtime.h"
#include "swarmplan/dds/peer_watch.h"
#include "swarmplan/runtime/drone_outcome.h"
#include "swarmplan/swarm/agent.h"

namespace swarmplan::dds {

/// What flyLoop ends with.
struct FlightEnd {
  /// reached_goal, timeout, "signal N" or blocked (runtime/drone_outcome.h; the detection of a
  /// blocking peer sets blocked and says by whom and for how long in `detail`)
  std::string reason = "running";
  std::string detail;       ///< why, in words, when short of the goal
  double reached_s = -1.0;  ///< runtime time it came to rest at the goal; < 0: not there
  std::vector<double> publish_lag_ms;
  std::uint64_t published = 0;
  int tracking_brakes = 0;  ///< brakes for a tracking error above the bound (PX4)
  double next_tracking_brake_s = 0.0;
};

/// Run times of the drone: start, flight start, goal, end (runtime time) and CPU.
struct DroneTimes {
  double start_s = 0.0;
  double flight_start_s = 0.0;
  double cpu_start_s = 0.0;
};

/// The agent JSON's outcome, exit_code (runtime/drone_outcome.h) and reached_goal.
void addOutcome(runtime::DroneOutcome outcome, nlohmann::json* j);

/// CPU time of this process so far, s.
double cpuSecondsSelf();

/// The outcome of a flight that ended with `f`: at rest at the goal counts however the loop
/// ended (a stop while lingering there), anything else is short of the goal.
runtime::DroneOutcome outcomeOf(const FlightEnd& f);

/// The drone's counters: setup::toJson of its AgentStats, plus what the runtime measured
/// (exit, times, transport, latency, liveness, tracking).
nlohmann::json finishCounters(const DroneRuntimeOptions& o, const swarm::Agent& agent,
                              const DdsTransport& transport,
                              const DdsTransportOptions& transport_options, const PeerWatch& peers,
                              const FlightEnd& f, const ControlResult& control,
                              const ControlShared& shared, const DroneTimes& times);

}  // namespace swarmplan::dds
