// The runs of a suite: one RunSpec per (scenario, mode, delay, [perception,] trial), with its
// seeds, overrides and run directory DIR/runs/<scenario>/<mode>/delay_<X>ms/[perception_<on|off>/]
// trial_<i>.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarmplan/bench/suite.h"
#include "swarmplan/config/scenario.h"
#include "swarmplan/run/overrides.h"

namespace swarmplan::bench {

struct RunSpec {
  std::size_t scenario_index = 0;  ///< into the loaded scenarios
  std::string scenario;            ///< scenario name (directory name)
  swarm::DelayMode mode = swarm::DelayMode::kCdd;
  double delay_ms = 0.0;
  std::optional<bool> perception;  ///< set when the suite has a perception axis
  int trial = 0;                   ///< 0-based
  run::RunOverrides overrides;     ///< mode, delay, δ_DC, seeds, compute model, time limit
  bool full_outputs = false;       ///< states.csv, trajectories.jsonl and flight.png too
  std::string run_dir;
};

/// The most runs one suite may expand to (scenarios x delays x modes x perception x trials):
/// 100 000 runs is about a day of the quick suite's runs on 2 cores and 100 000 directories.
inline constexpr int kMaxGridRuns = 100000;

/// "50" for 50 ms, "12.5" for 12.5 ms: the X of delay_<X>ms.
std::string delayLabel(double delay_ms);
/// DIR/runs/<scenario>/<mode>/delay_<X>ms/[perception_<on|off>/]trial_<i>, the scenario name
/// through safePathComponent.
std::string runDir(const std::string& out_dir, const std::string& scenario, swarm::DelayMode mode,
                   double delay_ms, int trial, std::optional<bool> perception = std::nullopt);

/// All runs in grid order (scenario, delay, mode, perception, trial). Trial i flies simulation seed
/// i and, for generated forests with vary_map_seed, map seed (scenario's seed + i). `trials`
/// overrides the suite's count when > 0. Throws config::ConfigError when two scenarios share a
/// (path-safe) name or the grid has more than kMaxGridRuns runs.
std::vector<RunSpec> expandGrid(const Suite& suite, const std::vector<config::Scenario>& scenarios,
                                const std::string& out_dir, int trials);

}  // namespace swarmplan::bench
