#include "swarmplan/config/scenario_loader.h"

#include <gtest/gtest.h>

#include <string>

namespace swarmplan::config {
namespace {

const std::string kMinimal = R"(
map:
  bounds: {min: [0, 0, 0], max: [10, 10, 2]}
agents:
  - {start: [1, 1, 1], goal: [9, 9, 1]}
  - {start: [1, 9, 1], goal: [9, 1, 1]}
)";

/// Expects parseScenario to throw a ConfigError whose message contains every fragment.
void expectError(const std::string& yaml, std::initializer_list<std::string> fragments) {
  try {
    parseScenario(yaml, "bad.yaml");
    FAIL() << "expected a ConfigError for:\n" << yaml;
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
    for (const auto& f : fragments)
      EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

TEST(ScenarioLoader, DefaultsFillMissingSections) {
  const Scenario s = parseScenario(kMinimal, "min.yaml");
  EXPECT_EQ(s.name, "min");
  EXPECT_EQ(s.agents.size(), 2u);
  EXPECT_DOUBLE_EQ(s.vehicle.v_max_mps, 2.0);
  EXPECT_DOUBLE_EQ(s.map.resolution_m, 0.2);
  EXPECT_EQ(s.planner.mode, DelayMode::kCdd);
  EXPECT_EQ(s.simulation.compute_model, ComputeModel::kFixed);
  EXPECT_TRUE(s.world.obstacles.empty());
}

TEST(ScenarioLoader, ShippedScenariosLoad) {
  const Scenario p =
      loadScenario(std::string(SWARMPLAN_SOURCE_DIR) + "/configs/scenarios/paper_table1.yaml");
  EXPECT_EQ(p.agents.size(), 3u);
  EXPECT_EQ(p.world.obstacles.size(), 150u);
  EXPECT_DOUBLE_EQ(p.vehicle.radius_m, 0.2);
  EXPECT_NEAR((p.agents[0].goal - p.agents[0].start).norm(), 21.5, 1.0);
  const Scenario c =
      loadScenario(std::string(SWARMPLAN_SOURCE_DIR) + "/configs/scenarios/circle10.yaml");
  ASSERT_EQ(c.agents.size(), 10u);
  for (const auto& a : c.agents) {
    EXPECT_NEAR(a.start.head<2>().norm(), 10.0, 1e-9);
    EXPECT_NEAR((a.start + a.goal).head<2>().norm(), 0.0, 1e-9);  // antipodal
    EXPECT_DOUBLE_EQ(a.start.z(), 1.0);
  }
}

TEST(ScenarioLoader, UnknownKeyNamesPathAndKnownKeys) {
  expectError(kMinimal + "vehicle: {v_maxx_mps: 3}\n",
              {"vehicle.v_maxx_mps", "unknown key", "v_max_mps"});
  expectError(kMinimal + "colour: red\n", {"colour", "unknown key"});
}

TEST(ScenarioLoader, WrongTypeIsNamed) {
  expectError(kMinimal + "vehicle: {v_max_mps: fast}\n",
              {"vehicle.v_max_mps", "expected a number", "fast"});
  expectError(kMinimal + "vehicle: 3\n", {"vehicle", "expected a mapping"});
  expectError(kMinimal + "planner: {max_topo_paths: 2.5}\n", {"planner.max_topo_paths", "integer"});
}

TEST(ScenarioLoader, OutOfRangeNamesAllowedRange) {
  expectError(kMinimal + "vehicle: {v_max_mps: -1}\n", {"vehicle.v_max_mps", "-1", "allowed"});
  expectError(kMinimal + "planner: {mode: fast}\n", {"planner.mode", "all, cdd, none"});
  expectError(kMinimal + "network: {loss_probability: 1.5}\n",
              {"network.loss_probability", "[0, 0.99]"});
}

TEST(ScenarioLoader, ResolutionMustBePositive) {
  expectError(R"(
map: {bounds: {min: [0, 0, 0], max: [10, 10, 2]}, resolution_m: 0}
agents: [{start: [1, 1, 1], goal: [9, 9, 1]}]
)",
              {"map.resolution_m", "allowed"});
}

TEST(ScenarioLoader, MissingRequiredValue) {
  expectError(R"(
agents: [{start: [1, 1, 1]}]
)",
              {"agents[0].goal", "missing"});
  expectError("map: {bounds: {min: [0, 0, 0]}}\nagents: [{start: [1,1,1], goal: [2,2,1]}]\n",
              {"map.bounds.max", "missing"});
  expectError("map: {bounds: {min: [0, 0, 0], max: [1, 1, 1]}}\n", {"agents", "at least one"});
}

TEST(ScenarioLoader, StartOutsideMap) {
  expectError(R"(
map: {bounds: {min: [0, 0, 0], max: [10, 10, 2]}}
agents: [{start: [11, 1, 1], goal: [9, 9, 1]}]
)",
              {"agents[0].start", "outside the map"});
}

TEST(ScenarioLoader, GoalInsideObstacle) {
  expectError(R"(
map:
  bounds: {min: [0, 0, 0], max: [10, 10, 2]}
  obstacles: [{type: box, min: [8, 8, 0], max: [10, 10, 2]}]
agents: [{start: [1, 1, 1], goal: [9, 9, 1]}]
)",
              {"agents[0].goal", "inside an obstacle"});
}

TEST(ScenarioLoader, DronesStartingTooClose) {
  expectError(R"(
map: {bounds: {min: [0, 0, 0], max: [10, 10, 2]}}
agents:
  - {start: [1, 1, 1], goal: [9, 9, 1]}
  - {start: [1.3, 1, 1], goal: [9, 1, 1]}
)",
              {"agents[0].start and agents[1].start", "0.300 m apart"});
}

TEST(ScenarioLoader, ImpossibleForestIsAConfigError) {
  expectError(R"(
map:
  bounds: {min: [0, 0, 0], max: [5, 5, 2]}
  generator: {seed: 1, num_boxes: 5000, num_cylinders: 0}
agents: [{start: [1, 1, 1], goal: [4, 4, 1]}]
)",
              {"map.generator"});
}

TEST(ScenarioLoader, YamlSyntaxErrorHasLine) {
  expectError("map: {bounds: [1, 2\nagents: 3\n", {"YAML syntax error"});
}

TEST(ScenarioLoader, MissingFile) {
  EXPECT_THROW(loadScenario("/nonexistent/scenario.yaml"), ConfigError);
}

}  // namespace
}  // namespace swarmplan::config
