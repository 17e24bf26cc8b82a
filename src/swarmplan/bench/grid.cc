#include "swarmplan/bench/grid.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "swarmplan/common/check.h"
#include "swarmplan/common/safe_path.h"
#include "swarmplan/config/config_error.h"
#include "swarmplan/config/scenario_loader.h"

namespace swarmplan::bench {

std::string delayLabel(double delay_ms) { return fmt::format("{}", delay_ms); }

std::string runDir(const std::string& out_dir, const std::string& scenario, swarm::DelayMode mode,
                   double delay_ms, int trial, std::optional<bool> perception) {
  std::filesystem::path p = std::filesystem::path(out_dir) / "runs" / safePathComponent(scenario) /
                            swarm::toString(mode) / fmt::format("delay_{}ms", delayLabel(delay_ms));
  if (perception) p /= *perception ? "perception_on" : "perception_off";
  return (p / fmt::format("trial_{}", trial)).string();
}

namespace {

/// A scenario that the suite flies with perception on needs a fused map per drone: refuse it
/// when that exceeds the cap (the loader checked the scenario's own setting only).
void requireMapMemory(const config::Scenario& sc, const std::vector<std::optional<bool>>& axis) {
  const bool on = std::any_of(axis.begin(), axis.end(), [&](const std::optional<bool>& p) {
    return p.value_or(sc.perception.enabled);
  });
  if (on) config::requirePerceptionMapMemory(sc);
}

}  // namespace

std::vector<RunSpec> expandGrid(const Suite& suite, const std::vector<config::Scenario>& scenarios,
                                const std::string& out_dir, int trials) {
  SP_CHECK(scenarios.size() == suite.entries.size(),
           "expandGrid: {} scenarios for the suite's {} entries (loadScenarios gives one each)",
           scenarios.size(), suite.entries.size());
  std::set<std::pair<std::string, int>> names;  // name, entry perception (-1 unset, 0 off, 1 on)
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const config::Scenario& s = scenarios[i];
    const std::optional<bool> entry = suite.entries[i].perception;
    const int entry_key = entry.has_value() ? (entry.value() ? 1 : 0) : -1;
    if (!names.insert({safePathComponent(s.name), entry_key}).second) {
      throw config::ConfigError(
          fmt::format("{}: scenarios: two scenarios are named '{}' (run directories would collide)",
                      suite.source_file, safePathComponent(s.name)));
    }
  }
  // Trials, modes and delays of entry si: its own, else the suite's; --trials replaces the
  // suite's count and caps an entry's.
  const auto trialsOf = [&](std::size_t si) {
    const std::optional<int> entry = suite.entries[si].trials;
    if (entry) return trials > 0 ? std::min(*entry, trials) : *entry;
    return trials > 0 ? trials : suite.trials;
  };
  const auto modesOf = [&](std::size_t si) -> const std::vector<swarm::DelayMode>& {
    const std::vector<swarm::DelayMode>& own = suite.entries[si].modes;
    return own.empty() ? suite.modes : own;
  };
  const auto delaysOf = [&](std::size_t si) -> const std::vector<double>& {
    const std::vector<double>& own = suite.entries[si].delays_ms;
    return own.empty() ? suite.delays_ms : own;
  };
  // No perception axis: one pass that keeps the scenario's own setting (or its entry's).
  std::vector<std::optional<bool>> axis;
  for (const bool p : suite.perception) axis.emplace_back(p);
  double total = 0.0;
  for (std::size_t si = 0; si < scenarios.size(); ++si) {
    total += static_cast<double>(delaysOf(si).size()) * modesOf(si).size() *
             std::max<std::size_t>(1, axis.size()) * trialsOf(si);
  }
  if (total > kMaxGridRuns) {
    throw config::ConfigError(fmt::format(
        "{}: the grid has {:.0f} runs ({} scenarios x their delays x their modes x {} perception "
        "x their trials) (allowed: at most {} runs; split the suite or lower trials)",
        suite.source_file, total, scenarios.size(),
        std::max<std::size_t>(1, axis.size()), kMaxGridRuns));
  }
  std::vector<RunSpec> runs;
  for (std::size_t si = 0; si < scenarios.size(); ++si) {
    const config::Scenario& sc = scenarios[si];
    const int n = trialsOf(si);
    std::vector<std::optional<bool>> perception = axis;
    const SuiteEntry& entry = suite.entries[si];
    if (perception.empty()) perception.push_back(entry.perception);
    requireMapMemory(sc, perception);
    const std::vector<double>& delays = delaysOf(si);
    for (std::size_t di = 0; di < delays.size(); ++di) {
      for (const swarm::DelayMode mode : modesOf(si)) {
        for (const std::optional<bool> per : perception) {
          for (int t = 0; t < n; ++t) {
            RunSpec r;
            r.scenario_index = si;
            r.scenario = sc.name;
            r.mode = mode;
            r.delay_ms = delays[di];
            r.trial = t;
            r.perception = per;
            r.overrides.perception = per;
            r.overrides.mode = mode;
            r.overrides.delay_ms = delays[di];
            // The suite's delta_dc_ms is parallel to its delays (an entry with its own delays
            // cannot have one: the loader refuses it).
            if (!suite.delta_dc_ms.empty()) r.overrides.delta_dc_ms = suite.delta_dc_ms[di];
            const auto step = static_cast<std::uint64_t>(t);
            r.overrides.seed = entry.seed.value_or(0) + step;
            if (sc.map.generator && (entry.map_seed || suite.vary_map_seed)) {
              r.overrides.map_seed = entry.map_seed.value_or(sc.map.generator->seed) +
                                     (suite.vary_map_seed ? step : 0);
            }
            r.overrides.compute = suite.compute;
            r.overrides.time_limit_s = suite.time_limit_s;
            r.full_outputs = suite.write_states == StatesPolicy::kAll ||
                             (suite.write_states == StatesPolicy::kSample && t == 0);
            r.run_dir = runDir(out_dir, sc.name, mode, r.delay_ms, t, per);
            runs.push_back(std::move(r));
          }
        }
      }
    }
  }
  return runs;
}

}  // namespace swarmplan::bench
