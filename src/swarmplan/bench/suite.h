// A benchmark suite (configs/bench/*.yaml): the grid scenarios x modes x delays [x perception]
// x trials that
// `swarmplan bench` flies, and how each trial is seeded. See README.md "Benchmark suites".
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarmplan/config/config_error.h"
#include "swarmplan/config/scenario.h"

namespace swarmplan::bench {

/// Which runs write states.csv (the largest file of a run directory).
enum class StatesPolicy { kSample, kAll, kNone };

struct Suite {
  std::string name;         ///< suite name (defaults to the file stem)
  std::string source_file;  ///< where it was loaded from
  /// Scenario files, resolved: a relative path is tried against the suite file's directory
  /// first, then against the repository root (the current directory when run from it).
  std::vector<std::string> scenario_files;
  /// Per scenario entry (parallel to scenario_files): a `{file, perception: on|off}` entry flies
  /// only that setting; unset: the suite's perception axis, or the scenario's own setting.
  std::vector<std::optional<bool>> scenario_perception;
  /// Per scenario entry: `{file, modes: [...]}` flies only these modes (empty: the suite's).
  std::vector<std::vector<swarm::DelayMode>> scenario_modes;
  /// Per scenario entry: `{file, trials: N}` flies N trials per cell (unset: the suite's). The
  /// command line's --trials caps it: min(N, --trials).
  std::vector<std::optional<int>> scenario_trials;
  std::vector<swarm::DelayMode> modes;  ///< delay handling per cell
  std::vector<double> delays_ms;        ///< one-way network delay per cell, ms
  /// δ_DC per delay (parallel to delays_ms), ms; empty: the scenario's rule (max delay + 50 ms).
  std::vector<double> delta_dc_ms;
  /// Perception per cell (true: on), the suite key `perception: [off, on]`; empty: no axis, every
  /// run flies the scenario's own perception setting.
  std::vector<bool> perception;
  int trials = 10;            ///< runs per (scenario, mode, delay) cell
  bool vary_map_seed = true;  ///< trial i flies forest seed base + i (base: the scenario's seed)
  config::ComputeModel compute = config::ComputeModel::kMeasured;  ///< planning time charged
  std::optional<double> time_limit_s;                 ///< simulated time limit override, s
  StatesPolicy write_states = StatesPolicy::kSample;  ///< sample: trial 0 of each cell only
};

/// Loads and checks a suite file (scenario files must exist; they are loaded later). Throws
/// config::ConfigError "FILE:LINE: KEY: reason" for unknown keys, empty lists, bad values.
Suite loadSuite(const std::string& path);
/// Same from YAML text; `source` names it in messages and anchors relative scenario paths.
Suite parseSuite(const std::string& yaml_text, const std::string& source);

std::string toString(StatesPolicy policy);

}  // namespace swarmplan::bench

namespace swarmplan {
template <>
struct EnumNames<bench::StatesPolicy> {
  static constexpr std::array table{NamedValue{bench::StatesPolicy::kSample, "sample"},
                                    NamedValue{bench::StatesPolicy::kAll, "all"},
                                    NamedValue{bench::StatesPolicy::kNone, "none"}};
};
}  // namespace swarmplan
