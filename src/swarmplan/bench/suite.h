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

/// One entry of a suite's `scenarios:` list: a file, or `{file, ...}` with the entry's own axes,
/// seeds and settings. The golden set (configs/bench/golden.yaml) pins whole flights this way.
struct SuiteEntry {
  /// The scenario file, resolved: a relative path is tried against the suite file's directory
  /// first, then against the repository root (the current directory when run from it).
  std::string file;
  /// `name:` the run directories' and tables' name (unset: the scenario's own); lets one file
  /// appear twice, e.g. with and without a pipeline stage.
  std::optional<std::string> name;
  /// `perception: on|off` flies only that setting; unset: the suite's axis or the scenario's own.
  std::optional<bool> perception;
  std::vector<swarm::DelayMode> modes;  ///< `modes: [...]` only these (empty: the suite's)
  std::vector<double> delays_ms;        ///< `delays_ms: [...]` only these (empty: the suite's)
  /// `trials: N` per cell (unset: the suite's); the command line's --trials caps it.
  std::optional<int> trials;
  /// `seed: S`: trial i flies simulation seed S + i (unset: i).
  std::optional<std::uint64_t> seed;
  /// `map_seed: M`: a generated forest's first seed (unset: the scenario's); vary_map_seed adds i.
  std::optional<std::uint64_t> map_seed;
  /// `set: [section.key=value, ...]`: applied after loading, as `swarmplan sim --set` does.
  std::vector<std::string> set;
};

struct Suite {
  std::string name;         ///< suite name (defaults to the file stem)
  std::string source_file;  ///< where it was loaded from
  std::vector<SuiteEntry> entries;  ///< the `scenarios:` list, in order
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
/// The scenario of entry i: loaded, its `set:` applied and its `name:` given. Throws
/// config::ConfigError; a bad setting is named "SUITE: scenarios[i].set[j]: reason".
config::Scenario loadEntryScenario(const Suite& suite, std::size_t i);
/// Every entry's scenario, in order.
std::vector<config::Scenario> loadScenarios(const Suite& suite);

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
