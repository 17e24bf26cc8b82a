// The section readers of the scenario loader (scenario_loader.cc), private to config/: the
// world's sections (world_sections.cc: map, vehicle, agents, network, simulation, perception)
// and the modules' sections read through their parameter tables (module_sections.cc: planner,
// optimizer, agent, delay_check).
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
/// `perception: on|off`, or the mapping {enabled, camera, fusion, ...}.
PerceptionSpec readPerception(YamlReader& root);
/// on | off (also true | false, which YAML spells the same way).
bool readSwitch(YamlReader& r, const std::string& key, bool fallback);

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
