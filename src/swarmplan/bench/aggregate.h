// Aggregates per (scenario, delay, mode, perception) cell, in the shape of the paper's Table I, and
// the Markdown table DIR/table.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "swarmplan/bench/confidence.h"
#include "swarmplan/bench/results.h"

namespace swarmplan::bench {

struct CellAggregate {
  std::string scenario;
  double delay_ms = 0.0;
  std::string mode;
  std::string perception;    ///< on | off
  double delta_dc_ms = 0.0;  ///< δ_DC of the cell's first run
  int num_agents = 0;
  int n = 0;                       ///< runs
  int collision_free = 0;          ///< runs without an inter-drone collision
  Interval collision_free_rate;    ///< Wilson 95%
  Interval obstacle_free_rate;     ///< Wilson 95%
  Interval reached_rate;           ///< all drones reached the goal, Wilson 95%
  Interval stops;                  ///< mean over runs of the per-run mean stops, t 95%
  Interval travel_time_s;          ///< mean over runs of the per-run mean travel time, t 95%
  double compute_ms_median = 0.0;  ///< median over runs of the per-run replan median
  double compute_ms_p99 = 0.0;     ///< median over runs of the per-run replan p99
  std::vector<double> compute_ms_run_medians;  ///< per-run medians (box plots)
  std::optional<double> min_distance_m;        ///< smallest inter-drone distance of any run
  double delay_check_failures_mean = 0.0;      ///< per run, summed over drones
  double real_time_factor_mean = 0.0;
  double planning_cpu_s_mean = 0.0;      ///< measured planning CPU per run, summed over drones
  double delay_check_cpu_ms_mean = 0.0;  ///< measured delay-check CPU per run, summed over drones
  /// Plan calls of every run pooled: % that returned a trajectory, and % that were waiting plans
  /// (source waiting); 0 when no run records its plan calls.
  double replan_success_pct = 0.0;
  double waiting_plan_pct = 0.0;
  Interval delay_check_failures;         ///< per run, summed over drones, t 95%
  Interval planning_cpu_s;               ///< per run, summed over drones, t 95%
  std::optional<double> peak_rss_mb_max;
};

/// Groups `records` (sorted as collectRuns returns them) into cells, in the same order.
std::vector<CellAggregate> aggregate(const std::vector<RunRecord>& records);

/// Writes table.md: one table per scenario, rows per (delay, mode, perception); `title` heads the
/// file; then the runs that failed (no result, `failed`) and the runs with a collision, an
/// obstacle collision or a drone short of its goal, each by its run directory. Throws
/// std::runtime_error when the file cannot be written.
void writeTableMd(const std::string& path, const std::string& title,
                  const std::vector<CellAggregate>& cells, const std::vector<RunRecord>& records,
                  const std::vector<FailedRun>& failed = {});

}  // namespace swarmplan::bench
