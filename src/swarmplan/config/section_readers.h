// The section readers of the scenario loader (scenario_loader.cc), private to config/: the
// world's sections (world_sections.cc: map, vehicle, agents, network, simulation) and the
// modules' sections read through their parameter tables (module_sections.cc: planner,
// optimizer, agent, delay_check, perception).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "swarmplan/config/param_reader.h"
#include "swarmplan/config/scenario.h"
#include "swarmplan/config/yaml_reader.h"

namespace swarmplan::config::sections {

MapSpec readMap(YamlReader r);
VehicleSpec readVehicle(YamlReader r);
std::vector<AgentSpec> readAgents(const YAML::Node& n, const std::string& file);
NetworkSpec readNetwork(YamlReader r);
SimulationSpec readSimulation(YamlReader r);
/// `perception: on|off` (enabled alone), or a mapping of perceptionSpecParams() with the
/// subsections camera (depthCameraParams) and fusion (fusedMapParams); a mapping means on unless
/// it says `enabled: off`. The fusion rules across keys (fusedMapOptionsError) and a key
/// fusion.inflation_m fail naming the key.
PerceptionSpec readPerception(YamlReader& root);

/// Why perception.fusion.inflation_m is no key (the loader's and --set's error).
inline constexpr const char* kFusionInflationIsNoKey =
    "not a key: the fused map is inflated as the ground-truth map is, by vehicle.radius_m + "
    "vehicle.tracking_bound_m + "
    "planner.safety_margin_m (remove it)";

/// The rule across sections: perception.camera.rate_hz <= simulation.control_rate_hz;
/// "perception.camera.rate_hz: ..." when `s` breaks it, else "".
[[nodiscard]] std::string cameraRateError(const Scenario& s);

/// planner: the profile first (its defaults for the planner, optimizer and agent sections), the
/// seed, then plannerParams(); a removed switch or a key that moved to another section fails
/// with what to write instead.
void readPlanner(YamlReader r, Scenario& s);

/// Reads a section whose every key is a row of `table`.
template <typename T>
void readSection(YamlReader r, const ParamTable<T>& table, T& out) {
  readTable(r, table, out);
  r.finish();
}

}  // namespace swarmplan::config::sections
