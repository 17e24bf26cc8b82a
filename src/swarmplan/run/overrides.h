// Per-run overrides of a loaded scenario (what `swarmplan sim` flags and benchmark cells change):
// delay-handling mode, network delay and jitter, δ_DC, seeds, compute model, time limit and
// perception on/off.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "swarmplan/config/scenario.h"

namespace swarmplan::run {

/// Every field is optional; an absent field keeps the scenario's value.
struct RunOverrides {
  std::optional<swarm::DelayMode> mode;         ///< delay_check.check.mode
  std::optional<double> delay_ms;               ///< network.delay_ms, one-way, ms
  std::optional<double> jitter_ms;              ///< network.jitter_ms, ms
  std::optional<double> delta_dc_ms;            ///< delay_check.delta_dc_ms (δ_DC), ms
  std::optional<std::uint64_t> seed;            ///< simulation.seed (network, planner)
  std::optional<std::uint64_t> map_seed;        ///< map.generator.seed (forests only)
  std::optional<config::ComputeModel> compute;  ///< simulation.compute_model
  std::optional<double> time_limit_s;           ///< simulation.time_limit_s, s
  std::optional<bool> perception;               ///< perception.enabled
};

/// "none" | "all" | "cdd" -> DelayMode; throws UsageError naming the value otherwise.
swarm::DelayMode parseDelayMode(const std::string& text);
/// "fixed" | "measured" -> ComputeModel; throws UsageError naming the value otherwise.
config::ComputeModel parseComputeModel(const std::string& text);

/// "on" | "off" -> true | false; throws UsageError naming the value otherwise.
bool parseOnOff(const std::string& text, const std::string& what);

/// Applies the overrides; rebuilds the world (and re-validates starts and goals) when the map
/// seed changes a generated forest. Throws config::ConfigError when the new forest cannot be
/// built or conflicts with the drones.
void applyOverrides(config::Scenario& scenario, const RunOverrides& overrides);

/// The overrides that are set, as a JSON object (recorded with every benchmark run).
nlohmann::json toJson(const RunOverrides& overrides);

}  // namespace swarmplan::run
