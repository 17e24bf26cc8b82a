#include "swarmplan/run/overrides.h"

#include <fmt/format.h>

#include "swarmplan/common/check.h"
#include "swarmplan/config/scenario_loader.h"

namespace swarmplan::run {

swarm::DelayMode parseDelayMode(const std::string& text) {
  if (text == "none") return swarm::DelayMode::kNone;
  if (text == "all") return swarm::DelayMode::kAll;
  if (text == "cdd") return swarm::DelayMode::kCdd;
  throw UsageError(fmt::format("unknown delay mode '{}' (allowed: none, all, cdd)", text));
}

config::ComputeModel parseComputeModel(const std::string& text) {
  if (text == "fixed") return config::ComputeModel::kFixed;
  if (text == "measured") return config::ComputeModel::kMeasured;
  throw UsageError(fmt::format("unknown compute model '{}' (allowed: fixed, measured)", text));
}

bool parseOnOff(const std::string& text, const std::string& what) {
  if (text == "on") return true;
  if (text == "off") return false;
  throw UsageError(fmt::format("unknown {} value '{}' (allowed: on, off)", what, text));
}

void applyOverrides(config::Scenario& s, const RunOverrides& o) {
  if (o.mode) s.planner.mode = *o.mode;
  if (o.delay_ms) s.network.delay_ms = *o.delay_ms;
  if (o.jitter_ms) s.network.jitter_ms = *o.jitter_ms;
  if (o.delta_dc_ms) s.planner.delta_dc_ms = *o.delta_dc_ms;
  if (o.seed) s.simulation.seed = *o.seed;
  if (o.compute) s.simulation.compute_model = *o.compute;
  if (o.time_limit_s) s.simulation.time_limit_s = *o.time_limit_s;
  if (o.perception) s.perception.enabled = *o.perception;
  if (o.map_seed && s.map.generator && s.map.generator->seed != *o.map_seed) {
    s.map.generator->seed = *o.map_seed;
    s.world = config::buildWorld(s);
    config::validateScenario(s);
  }
}

nlohmann::json toJson(const RunOverrides& o) {
  nlohmann::json j = nlohmann::json::object();
  if (o.mode) j["mode"] = swarm::toString(*o.mode);
  if (o.delay_ms) j["delay_ms"] = *o.delay_ms;
  if (o.jitter_ms) j["jitter_ms"] = *o.jitter_ms;
  if (o.delta_dc_ms) j["delta_dc_ms"] = *o.delta_dc_ms;
  if (o.seed) j["seed"] = *o.seed;
  if (o.map_seed) j["map_seed"] = *o.map_seed;
  if (o.compute) j["compute_model"] = config::toString(*o.compute);
  if (o.time_limit_s) j["time_limit_s"] = *o.time_limit_s;
  if (o.perception) j["perception"] = *o.perception ? "on" : "off";
  return j;
}

}  // namespace swarmplan::run
