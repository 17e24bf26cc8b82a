#include "swarmplan/run/overrides.h"

#include <fmt/format.h>

#include "swarmplan/common/check.h"
#include "swarmplan/config/scenario_loader.h"

namespace swarmplan::run {

namespace {
/// The enum named `text`; a UsageError listing the allowed names otherwise.
template <typename E>
E parseOrThrow(const std::string& text, const char* what) {
  if (const auto v = parseEnum<E>(text)) return *v;
  throw UsageError(fmt::format("unknown {} '{}' (allowed: {})", what, text, enumNamesJoined<E>()));
}
}  // namespace

swarm::DelayMode parseDelayMode(const std::string& text) {
  return parseOrThrow<swarm::DelayMode>(text, "delay mode");
}

config::ComputeModel parseComputeModel(const std::string& text) {
  return parseOrThrow<config::ComputeModel>(text, "compute model");
}

bool parseOnOff(const std::string& text, const std::string& what) {
  if (text == "on") return true;
  if (text == "off") return false;
  throw UsageError(fmt::format("unknown {} value '{}' (allowed: on, off)", what, text));
}

void applyOverrides(config::Scenario& s, const RunOverrides& o) {
  if (o.mode) s.delay_check.check.mode = *o.mode;
  if (o.delay_ms) s.network.delay_ms = *o.delay_ms;
  if (o.jitter_ms) s.network.jitter_ms = *o.jitter_ms;
  if (o.delta_dc_ms) s.delay_check.delta_dc_ms = *o.delta_dc_ms;
  if (o.seed) s.simulation.seed = *o.seed;
  if (o.compute) s.simulation.compute_model = *o.compute;
  if (o.time_limit_s) s.simulation.time_limit_s = *o.time_limit_s;
  if (o.perception) s.perception.enabled = *o.perception;
  if (o.perception && *o.perception) config::requirePerceptionMapMemory(s);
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
