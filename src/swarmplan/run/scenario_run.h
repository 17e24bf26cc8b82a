// From a loaded Scenario to a finished simulation run: builds the maps, one Planner and Agent
// per drone, the network and the SwarmWorld, runs it and writes the run directory
// (summary.json, states.csv, trajectories.jsonl, map.json, flight.png). Used by `swarmplan sim`
// and by the benchmark runner.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "swarmplan/analysis/flight_metrics.h"
#include "swarmplan/config/scenario.h"
#include "swarmplan/map/esdf.h"
#include "swarmplan/map/obstacle_field.h"
#include "swarmplan/map/occupancy_grid.h"
#include "swarmplan/planner/planner.h"
#include "swarmplan/sim/swarm_world.h"
#include "swarmplan/swarm/agent.h"

namespace swarmplan::run {

/// The ground-truth maps: shared by every planner with perception off; with perception on, each
/// drone plans on its own fused map and these only score the maps (summary "perception").
struct WorldMaps {
  std::unique_ptr<map::OccupancyGrid> inflated;  ///< obstacles inflated by radius + margin
  std::unique_ptr<map::Esdf> esdf;               ///< ESDF of the obstacles (not inflated)
  std::unique_ptr<map::ObstacleField> exact;     ///< exact distance to the shapes, for CHECK
};
WorldMaps buildMaps(const map::WorldMap& world, double inflation_m);

/// Largest one-way delay the scenario's network can produce, seconds.
double maxNetworkDelayS(const config::NetworkSpec& net);
/// δ_DC actually used: planner.delta_dc_ms, or max delay + 50 ms (0 in mode none).
double deltaDcS(const config::Scenario& s);
/// t_max actually used: planner.t_max_ms, or horizon_m / v_max (see README "CDD").
double tMaxS(const config::Scenario& s);

planner::PlannerOptions plannerOptions(const config::Scenario& s);
swarm::AgentOptions agentOptions(const config::Scenario& s, int id);

struct RunOptions {
  std::string out_dir;       ///< empty: write nothing
  bool write_states = true;  ///< states.csv (large for long runs)
  bool write_trajectories = true;
  bool write_picture = true;
  bool progress = false;  ///< one line per simulated 5 s on stderr
  /// If set, every plan request of every drone is appended here (benchmarks replay them).
  std::vector<planner::PlanRequest>* plan_requests = nullptr;
};

struct RunOutcome {
  nlohmann::json summary;  ///< what summary.json holds
  sim::SwarmRunResult result;
  double wall_time_s = 0.0;
};

/// Runs the scenario as configured (mode, delay and seeds from the scenario). Throws
/// std::runtime_error when outputs cannot be written.
RunOutcome runSimulation(const config::Scenario& s, const RunOptions& options);

/// The flight metrics as summary.json reports them (shared with the DDS launcher).
nlohmann::json metricsJson(const analysis::SwarmMetrics& m);
/// The run-identity part of summary.json (scenario, mode, seeds, network, δ_DC, t_max, compute
/// model, git commit, drone count) and the replan compute-time quantiles, added to `summary`.
/// Shared by `swarmplan sim` and the DDS launcher.
void addRunHeader(nlohmann::json& summary, const config::Scenario& s,
                  const std::string& compute_model, const std::vector<double>& compute_ms);
/// flight.png: the world, the flown paths, starts and goals, with a title line.
void drawFlight(const config::Scenario& s, const std::vector<Path>& paths, const std::string& file,
                const std::string& title);

/// Recomputes the flight metrics from a run directory's states.csv and map.json with the
/// scenario's goals and radius: the same figures summary.json reports, from the written states.
nlohmann::json recomputeFromStates(const std::string& run_dir, const config::Scenario& s);

}  // namespace swarmplan::run
