#include "swarmplan/config/scenario_loader.h"

#include <gtest/gtest.h>

#include "scenario_text.h"

#include <string>

namespace swarmplan::config {
namespace {

const std::string& kMinimal = testing::kTwoDrones;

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
  EXPECT_EQ(s.delay_check.check.mode, DelayMode::kCdd);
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
  expectError(kMinimal + "delay_check: {mode: fast}\n", {"delay_check.mode", "all, cdd, none"});
  expectError(kMinimal + "planner: {mode: cdd}\n", {"planner.mode", "moved to delay_check.mode"});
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

TEST(ScenarioLoader, PerceptionDefaultsOffAndParsesEverySetting) {
  EXPECT_FALSE(parseScenario(kMinimal, "min.yaml").perception.enabled);
  EXPECT_TRUE(parseScenario(kMinimal + "perception: on\n", "p.yaml").perception.enabled);
  EXPECT_FALSE(parseScenario(kMinimal + "perception: off\n", "p.yaml").perception.enabled);
  const Scenario s = parseScenario(kMinimal + R"(
perception:
  enabled: on
  camera: {width_px: 80, height_px: 60, fov_deg: 100, range_m: 4, rate_hz: 10,
           noise_stddev_m: 0.01, noise_stddev_per_m: 0.002}
  fusion: {hit_log_odds: 0.9, miss_log_odds: -0.3, min_log_odds: -1.5, max_log_odds: 3,
           occupied_threshold_log_odds: 0.7, unknown: occupied, pixel_stride: 1,
           hit_overrides_free: off, occupied_clear_radius_m: 0.05, esdf_margin_m: 1.5}
  initial_scan_frames: 6
  start_free_radius_m: 0.8
  max_yaw_rate_dps: 90
  yaw_lookahead_s: 0.5
)",
                                   "p.yaml");
  const PerceptionSpec& p = s.perception;
  EXPECT_TRUE(p.enabled);
  EXPECT_EQ(p.camera.width_px, 80);
  EXPECT_EQ(p.camera.height_px, 60);
  EXPECT_DOUBLE_EQ(p.camera.horizontal_fov_deg, 100.0);
  EXPECT_DOUBLE_EQ(p.camera.max_range_m, 4.0);
  EXPECT_DOUBLE_EQ(p.camera.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(p.camera.noise_stddev_m, 0.01);
  EXPECT_DOUBLE_EQ(p.camera.noise_stddev_per_m, 0.002);
  EXPECT_DOUBLE_EQ(p.fusion.hit_log_odds, 0.9);
  EXPECT_DOUBLE_EQ(p.fusion.miss_log_odds, -0.3);
  EXPECT_DOUBLE_EQ(p.fusion.min_log_odds, -1.5);
  EXPECT_DOUBLE_EQ(p.fusion.max_log_odds, 3.0);
  EXPECT_DOUBLE_EQ(p.fusion.occupied_threshold_log_odds, 0.7);
  EXPECT_EQ(p.fusion.unknown_policy, perception::UnknownPolicy::kOccupied);
  EXPECT_EQ(p.fusion.pixel_stride, 1);
  EXPECT_FALSE(p.fusion.hit_overrides_free);
  EXPECT_DOUBLE_EQ(p.fusion.occupied_clear_radius_m, 0.05);
  EXPECT_DOUBLE_EQ(p.fusion.esdf_margin_m, 1.5);
  EXPECT_EQ(p.initial_scan_frames, 6);
  EXPECT_DOUBLE_EQ(p.start_free_radius_m, 0.8);
  EXPECT_DOUBLE_EQ(p.max_yaw_rate_dps, 90.0);
  EXPECT_DOUBLE_EQ(p.yaw_lookahead_s, 0.5);
  // A mapping without `enabled` means on; the defaults match the issue's camera.
  const Scenario d = parseScenario(kMinimal + "perception: {initial_scan_frames: 1}\n", "p.yaml");
  EXPECT_TRUE(d.perception.enabled);
  EXPECT_EQ(d.perception.camera.width_px, 160);
  EXPECT_EQ(d.perception.camera.height_px, 120);
  EXPECT_DOUBLE_EQ(d.perception.camera.horizontal_fov_deg, 90.0);
  EXPECT_DOUBLE_EQ(d.perception.camera.max_range_m, 5.0);
  EXPECT_DOUBLE_EQ(d.perception.camera.rate_hz, 15.0);
  EXPECT_EQ(d.perception.fusion.unknown_policy, perception::UnknownPolicy::kFree);
}

TEST(ScenarioLoader, PerceptionErrorsNameKeyAndAllowedRange) {
  expectError(kMinimal + "perception: maybe\n", {"bad.yaml:", "perception", "allowed: on, off"});
  expectError(kMinimal + "perception: {enabled: sometimes}\n",
              {"perception.enabled", "allowed", "on"});
  expectError(kMinimal + "perception: {camera: {fov_deg: 190}}\n",
              {"bad.yaml:", "perception.camera.fov_deg", "190", "[1, 170]"});
  expectError(kMinimal + "perception: {camera: {width_px: 2}}\n",
              {"perception.camera.width_px", "allowed"});
  expectError(kMinimal + "perception: {camera: {range_m: 0}}\n",
              {"perception.camera.range_m", "allowed"});
  expectError(kMinimal + "perception: {camera: {noise_stddev_m: -0.1}}\n",
              {"perception.camera.noise_stddev_m", "allowed"});
  expectError(kMinimal + "perception: {camera: {rate_hz: 1000}}\n",
              {"perception.camera.rate_hz", "allowed"});
  expectError(
      kMinimal + "simulation: {control_rate_hz: 100}\nperception: {camera: {rate_hz: 150}}\n",
      {"perception.camera.rate_hz", "control_rate_hz"});
  expectError(kMinimal + "perception: {camera: {fov: 90}}\n",
              {"perception.camera.fov", "unknown key", "fov_deg"});
  expectError(kMinimal + "perception: {fusion: {unknown: maybe}}\n",
              {"perception.fusion.unknown", "free, occupied"});
  expectError(kMinimal + "perception: {fusion: {miss_log_odds: 0.5}}\n",
              {"perception.fusion.miss_log_odds", "allowed"});
  expectError(kMinimal + "perception: {fusion: {occupied_threshold_log_odds: 4}}\n",
              {"perception.fusion.occupied_threshold_log_odds", "max_log_odds"});
  expectError(kMinimal + "perception: {fusion: {pixel_stride: 0}}\n",
              {"perception.fusion.pixel_stride", "allowed"});
  expectError(kMinimal + "perception: {initial_scan_frames: 0}\n",
              {"perception.initial_scan_frames", "[1, 36]"});
  expectError(kMinimal + "perception: {start_free_radius_m: -1}\n",
              {"perception.start_free_radius_m", "allowed"});
  expectError(kMinimal + "perception: {camera: 5}\n", {"perception.camera", "mapping"});
  expectError(kMinimal + "perception: {fusion: {inflation_m: 0.3}}\n",
              {"bad.yaml:", "perception.fusion.inflation_m", "not a key", "vehicle.radius_m"});
  expectError(kMinimal + "perception: {fusion: {min_log_odds: -0.1}}\n",
              {"perception.fusion.min_log_odds", "above miss_log_odds"});
  expectError(kMinimal + "perception: {brake_decel_mps2: 40}\n",
              {"perception.brake_decel_mps2", "[0.5, 30]"});
}

TEST(ScenarioLoader, YamlSyntaxErrorHasLine) {
  expectError("map: {bounds: [1, 2\nagents: 3\n", {"YAML syntax error"});
}

TEST(ScenarioLoader, MissingFile) {
  EXPECT_THROW(loadScenario("/nonexistent/scenario.yaml"), ConfigError);
}

}  // namespace
}  // namespace swarmplan::config
