// Flies the runs of a suite in J worker processes (fork per run), skipping runs whose
// summary.json is already on disk. Each run writes its own directory; the worker adds a "bench"
// block to summary.json (suite, trial, overrides, peak RSS of the worker, jobs).
//
// Processes rather than threads: per-run peak memory (getrusage ru_maxrss of the worker is that
// run's peak) and no shared allocator. Under the `measured` compute model concurrent runs share
// the CPU cores: the charged planning time is each plan call's thread CPU time, which sharing
// does not lengthen, but caches and memory bandwidth are shared; use --jobs 1 for clean timing.
// Each run flies its drones on RunnerOptions::threads threads (created inside the worker, after
// the fork).
#pragma once

#include <string>
#include <vector>

#include "swarmplan/bench/grid.h"
#include "swarmplan/bench/suite.h"
#include "swarmplan/config/scenario.h"

namespace swarmplan::bench {

struct RunnerOptions {
  std::string out_dir;        ///< DIR
  int jobs = 1;               ///< concurrent worker processes, >= 1
  int threads = 1;            ///< threads per run (run::RunOptions::threads), >= 1
  bool progress_bar = false;  ///< redrawn bar (terminal) instead of one line per run
  bool quiet = false;         ///< no progress output at all
};

struct RunnerReport {
  int total = 0;    ///< runs in the grid
  int skipped = 0;  ///< already on disk
  int ran = 0;      ///< flown this session and written
  int failed = 0;   ///< worker failed (reason in the run's error.txt)
  double wall_s = 0.0;
};

/// True when DIR/summary.json exists and parses as a JSON object.
bool runCompleted(const std::string& run_dir);

/// Flies every run of `runs` not completed yet. `scenarios` are the suite's loaded scenarios
/// (RunSpec::scenario_index points into them).
RunnerReport runGrid(const Suite& suite, const std::vector<config::Scenario>& scenarios,
                     const std::vector<RunSpec>& runs, const RunnerOptions& options);

/// Threads per run when none is asked for: max(1, hardware threads / jobs), so that J jobs of T
/// threads fill the cores once.
[[nodiscard]] int defaultRunThreads(int jobs);

/// Flies one run in this process with `threads` threads and writes its directory (used by the
/// workers).
void runOne(const Suite& suite, const config::Scenario& base, const RunSpec& spec, int jobs,
            int threads);

}  // namespace swarmplan::bench
