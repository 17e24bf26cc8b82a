// Per-run records read back from the run directories on disk (DIR/runs/**/summary.json) and
// written as DIR/results.csv, one row per run. Every aggregate is computed from these records.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace swarmplan::bench {

struct RunRecord {
  std::string scenario;
  std::string mode;        ///< none | all | cdd
  std::string perception;  ///< on | off (summary "perception.enabled"; off when absent)
  double delay_ms = 0.0;
  double delta_dc_ms = 0.0;  ///< δ_DC used (0 in mode none)
  int trial = 0;
  std::uint64_t seed = 0;
  std::uint64_t map_seed = 0;
  int num_agents = 0;
  bool collision_free = false;
  bool obstacle_collision_free = false;
  bool all_reached_goal = false;
  double mean_travel_time_s = 0.0;
  double mean_stops = 0.0;
  double compute_ms_median = 0.0;
  double compute_ms_p99 = 0.0;
  std::optional<double> min_inter_agent_distance_m;  ///< absent with one drone
  long delay_check_failures = 0;                     ///< sum over drones
  long replans = 0;                                  ///< sum over drones
  long plan_failures = 0;  ///< plan calls without a trajectory, sum over drones
  long waiting_plans = 0;  ///< successful plan calls that were waiting plans (source waiting), sum over drones
  /// Measured thread CPU (whatever the compute model), summed over drones: every plan call, and
  /// the delay check's tests of received trajectories (Alg. 3).
  double planning_cpu_s = 0.0;
  double delay_check_cpu_ms = 0.0;
  long delay_check_tests = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;      ///< simulated seconds per wall second
  int threads = 0;                    ///< threads that flew the drones (0: not recorded)
  std::optional<double> peak_rss_mb;  ///< worker process peak (ru_maxrss)
  std::string compute_model;
  std::string git_commit;
  std::string run_dir;  ///< relative to DIR
};

/// Reads every DIR/runs/**/summary.json (unreadable ones are reported on stderr and skipped),
/// sorted by scenario, delay, mode (none, all, cdd, then others), perception (off, on) and trial.
std::vector<RunRecord> collectRuns(const std::string& out_dir);

/// A run directory without a result: the worker failed (error.txt) or died, or the run was
/// interrupted. Not in any aggregate; table.md lists it.
struct FailedRun {
  std::string run_dir;  ///< relative to DIR
  std::string reason;   ///< error.txt's first line, or why there is none
};

/// Every leaf directory of DIR/runs/ without a summary.json, sorted by path.
std::vector<FailedRun> collectFailedRuns(const std::string& out_dir);

/// Order of modes in tables and plots: none, all, cdd, then alphabetical.
int modeRank(const std::string& mode);

/// Writes the CSV (header + one row per record); throws std::runtime_error on failure.
void writeResultsCsv(const std::string& path, const std::vector<RunRecord>& records);

}  // namespace swarmplan::bench
