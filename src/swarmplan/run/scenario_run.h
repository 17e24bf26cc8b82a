// From a loaded Scenario to a finished simulation run, in named stages: buildRunSetup (the maps,
// one Planner and Agent per drone, the network and the SwarmWorld; setup/ computes their
// options) -> flySwarm (runs the world, writing states.csv and trajectories.jsonl as it goes) ->
// collectSummary (summary.json) -> writeRunDirectory (summary.json, map.json, flight.png).
// Used by `swarmplan sim` and by the benchmark runner.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swarmplan/config/scenario.h"
#include "swarmplan/planner/plan_types.h"
#include "swarmplan/sim/swarm_world.h"

namespace swarmplan::run {

struct RunOptions {
  std::string out_dir;       ///< empty: write nothing
  bool write_states = true;  ///< states.csv (large for long runs)
  bool write_trajectories = true;
  bool write_picture = true;
  bool write_summary = true;  ///< summary.json (the bench runner writes its own, with more)
  bool progress = false;      ///< one line per simulated 5 s on stderr
  /// If set, every plan request of every drone is appended here (benchmarks replay them), in the
  /// order of a sequential run: by plan time, then by drone id.
  std::vector<planner::PlanRequest>* plan_requests = nullptr;
  /// Threads that fly the drones (sim::SwarmWorldOptions::threads); 0: one per core. The run's
  /// outputs do not depend on it, except the timing fields (wall_time_s, real_time_factor, and
  /// with compute: measured every charged planning time).
  int threads = 0;
};

struct RunOutcome {
  nlohmann::json summary;  ///< what summary.json holds
  sim::SwarmRunResult result;
  double wall_time_s = 0.0;
};

/// Runs the scenario as configured (mode, delay and seeds from the scenario). Every file is written
/// atomically, summary.json last. Throws IoError when an output cannot be written.
RunOutcome runSimulation(const config::Scenario& s, const RunOptions& options);

}  // namespace swarmplan::run
