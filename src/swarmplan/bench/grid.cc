#include "swarmplan/bench/grid.h"

#include <fmt/format.h>

#include <filesystem>
#include <set>

#include "swarmplan/config/config_error.h"

namespace swarmplan::bench {

std::string delayLabel(double delay_ms) { return fmt::format("{}", delay_ms); }

std::string runDir(const std::string& out_dir, const std::string& scenario, swarm::DelayMode mode,
                   double delay_ms, int trial, std::optional<bool> perception) {
  std::filesystem::path p = std::filesystem::path(out_dir) / "runs" / scenario /
                            swarm::toString(mode) / fmt::format("delay_{}ms", delayLabel(delay_ms));
  if (perception) p /= *perception ? "perception_on" : "perception_off";
  return (p / fmt::format("trial_{}", trial)).string();
}

std::vector<RunSpec> expandGrid(const Suite& suite, const std::vector<config::Scenario>& scenarios,
                                const std::string& out_dir, int trials) {
  std::set<std::pair<std::string, int>> names;  // name, entry perception (-1 unset, 0 off, 1 on)
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const config::Scenario& s = scenarios[i];
    const std::optional<bool> entry =
        i < suite.scenario_perception.size() ? suite.scenario_perception[i] : std::nullopt;
    if (!names.insert({s.name, entry ? static_cast<int>(*entry) : -1}).second) {
      throw config::ConfigError(
          fmt::format("{}: scenarios: two scenarios are named '{}' (run directories would collide)",
                      suite.source_file, s.name));
    }
  }
  const int n = trials > 0 ? trials : suite.trials;
  // No perception axis: one pass that keeps the scenario's own setting (or its entry's).
  std::vector<std::optional<bool>> axis;
  for (const bool p : suite.perception) axis.emplace_back(p);
  std::vector<RunSpec> runs;
  for (std::size_t si = 0; si < scenarios.size(); ++si) {
    const config::Scenario& sc = scenarios[si];
    std::vector<std::optional<bool>> perception = axis;
    if (perception.empty()) {
      perception.push_back(si < suite.scenario_perception.size() ? suite.scenario_perception[si]
                                                                 : std::nullopt);
    }
    for (std::size_t di = 0; di < suite.delays_ms.size(); ++di) {
      for (const swarm::DelayMode mode : suite.modes) {
        for (const std::optional<bool> per : perception) {
          for (int t = 0; t < n; ++t) {
            RunSpec r;
            r.scenario_index = si;
            r.scenario = sc.name;
            r.mode = mode;
            r.delay_ms = suite.delays_ms[di];
            r.trial = t;
            r.perception = per;
            r.overrides.perception = per;
            r.overrides.mode = mode;
            r.overrides.delay_ms = suite.delays_ms[di];
            if (!suite.delta_dc_ms.empty()) r.overrides.delta_dc_ms = suite.delta_dc_ms[di];
            r.overrides.seed = static_cast<std::uint64_t>(t);
            if (suite.vary_map_seed && sc.map.generator) {
              r.overrides.map_seed = sc.map.generator->seed + static_cast<std::uint64_t>(t);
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
