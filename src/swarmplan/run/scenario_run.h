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
  /// If set, every plan request of every drone is appended here (benchmarks replay them).
  std::vector<planner::PlanRequest>* plan_requests = nullptr;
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
