#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_test_util.h"
#include "swarmplan/bench/grid.h"
#include "swarmplan/bench/suite.h"
#include "swarmplan/config/scenario_loader.h"

namespace swarmplan::bench {
namespace {

using testing::sourcePath;

std::string scenarioLine() {
  return "scenarios: [" + sourcePath("configs/scenarios/paper_table1.yaml") + "]\n";
}

/// The ConfigError message of parsing `text`, or "" when it parses.
std::string errorOf(const std::string& text) {
  try {
    (void)parseSuite(text, "suite_x.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(BenchSuite, ParsesAFullSuite) {
  const Suite s = parseSuite("name: t\n" + scenarioLine() +
                                 "modes: [none, cdd]\ndelays_ms: [0, 50]\ndelta_dc_ms: [75, 125]\n"
                                 "trials: 3\nvary_map_seed: false\ncompute: fixed\n"
                                 "time_limit_s: 20\nwrite_states: none\n",
                             "suite_x.yaml");
  EXPECT_EQ(s.name, "t");
  ASSERT_EQ(s.modes.size(), 2u);
  EXPECT_EQ(s.modes[1], swarm::DelayMode::kCdd);
  EXPECT_EQ(s.delays_ms, (std::vector<double>{0, 50}));
  EXPECT_EQ(s.delta_dc_ms, (std::vector<double>{75, 125}));
  EXPECT_EQ(s.trials, 3);
  EXPECT_FALSE(s.vary_map_seed);
  EXPECT_EQ(s.compute, config::ComputeModel::kFixed);
  EXPECT_EQ(s.time_limit_s, 20.0);
  EXPECT_EQ(s.write_states, StatesPolicy::kNone);
}

TEST(BenchSuite, DefaultsAndNameFromFile) {
  const Suite s = parseSuite(scenarioLine() + "modes: [cdd]\ndelays_ms: [50]\n", "dir/quick.yaml");
  EXPECT_EQ(s.name, "quick");
  EXPECT_EQ(s.compute, config::ComputeModel::kMeasured);
  EXPECT_TRUE(s.vary_map_seed);
  EXPECT_EQ(s.write_states, StatesPolicy::kSample);
  EXPECT_TRUE(s.delta_dc_ms.empty());
}

TEST(BenchSuite, UnknownKeyNamesFileLineAndKey) {
  const std::string e = errorOf(scenarioLine() + "modes: [cdd]\ndelays_ms: [50]\ntrails: 3\n");
  EXPECT_NE(e.find("suite_x.yaml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("trails"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(BenchSuite, EmptyAndMissingListsAreErrors) {
  std::string e = errorOf(scenarioLine() + "modes: []\ndelays_ms: [50]\n");
  EXPECT_NE(e.find("suite_x.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("modes"), std::string::npos) << e;
  EXPECT_NE(e.find("at least one"), std::string::npos) << e;
  e = errorOf(scenarioLine() + "modes: [cdd]\n");
  EXPECT_NE(e.find("delays_ms"), std::string::npos) << e;
  e = errorOf("modes: [cdd]\ndelays_ms: [50]\n");
  EXPECT_NE(e.find("scenarios"), std::string::npos) << e;
}

TEST(BenchSuite, BadValuesNameTheEntry) {
  std::string e = errorOf(scenarioLine() + "modes: [cdd, fast]\ndelays_ms: [50]\n");
  EXPECT_NE(e.find("modes[1]"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed: none, all, cdd"), std::string::npos) << e;
  e = errorOf(scenarioLine() + "modes: [cdd]\ndelays_ms: [50, -1]\n");
  EXPECT_NE(e.find("delays_ms[1]"), std::string::npos) << e;
  e = errorOf(scenarioLine() + "modes: [cdd]\ndelays_ms: [0, 50]\ndelta_dc_ms: [75]\n");
  EXPECT_NE(e.find("delta_dc_ms"), std::string::npos) << e;
  EXPECT_NE(e.find("parallel"), std::string::npos) << e;
  e = errorOf("scenarios: [no/such/file.yaml]\nmodes: [cdd]\ndelays_ms: [50]\n");
  EXPECT_NE(e.find("scenarios[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("no/such/file.yaml"), std::string::npos) << e;
  e = errorOf(scenarioLine() + "modes: [cdd]\ndelays_ms: [50]\ncompute: exact\n");
  EXPECT_NE(e.find("compute"), std::string::npos) << e;
  e = errorOf(scenarioLine() + "modes: [cdd]\ndelays_ms: [50]\ntrials: 0\n");
  EXPECT_NE(e.find("trials"), std::string::npos) << e;
}

TEST(BenchSuite, GridSeedsAndDirectories) {
  const Suite s = parseSuite(scenarioLine() +
                                 "modes: [none, cdd]\ndelays_ms: [0, 50]\ndelta_dc_ms: [75, 125]\n"
                                 "trials: 3\n",
                             "suite_x.yaml");
  const std::vector<config::Scenario> sc = {config::loadScenario(s.entries[0].file)};
  const auto runs = expandGrid(s, sc, "/tmp/b", 0);
  ASSERT_EQ(runs.size(), 12u);
  const RunSpec& r = runs[3 * 2 + 2];  // delay 50, mode none, trial 2
  EXPECT_EQ(r.delay_ms, 50.0);
  EXPECT_EQ(r.mode, swarm::DelayMode::kNone);
  EXPECT_EQ(r.trial, 2);
  EXPECT_EQ(*r.overrides.seed, 2u);
  EXPECT_EQ(*r.overrides.map_seed, 3u);  // scenario forest seed 1 + trial 2
  EXPECT_EQ(*r.overrides.delta_dc_ms, 125.0);
  EXPECT_EQ(r.run_dir, "/tmp/b/runs/paper_table1/none/delay_50ms/trial_2");
  EXPECT_FALSE(r.full_outputs);
  EXPECT_TRUE(runs[0].full_outputs);
  EXPECT_EQ(expandGrid(s, sc, "/tmp/b", 1).size(), 4u);
}

TEST(BenchSuite, PerceptionAxis) {
  const Suite s = parseSuite(scenarioLine() +
                                 "modes: [cdd]\ndelays_ms: [50]\n"
                                 "perception: [off, on]\ntrials: 2\n",
                             "suite_x.yaml");
  EXPECT_EQ(s.perception, (std::vector<bool>{false, true}));
  const std::vector<config::Scenario> sc = {config::loadScenario(s.entries[0].file)};
  const auto runs = expandGrid(s, sc, "/tmp/b", 0);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_FALSE(*runs[1].perception);
  EXPECT_FALSE(*runs[1].overrides.perception);
  EXPECT_EQ(runs[1].trial, 1);
  EXPECT_TRUE(*runs[2].overrides.perception);
  EXPECT_EQ(runs[2].trial, 0);
  EXPECT_EQ(runs[2].run_dir, "/tmp/b/runs/paper_table1/cdd/delay_50ms/perception_on/trial_0");
  EXPECT_EQ(runs[1].run_dir, "/tmp/b/runs/paper_table1/cdd/delay_50ms/perception_off/trial_1");
  EXPECT_EQ(run::toJson(runs[2].overrides)["perception"], "on");
  // Without the axis the scenario's own setting stays and the directories keep their layout.
  const Suite plain = parseSuite(scenarioLine() + "modes: [cdd]\ndelays_ms: [50]\n", "x.yaml");
  const auto plain_runs = expandGrid(plain, sc, "/tmp/b", 1);
  ASSERT_EQ(plain_runs.size(), 1u);
  EXPECT_FALSE(plain_runs[0].overrides.perception.has_value());
  EXPECT_EQ(plain_runs[0].run_dir, "/tmp/b/runs/paper_table1/cdd/delay_50ms/trial_0");

  std::string e = errorOf(scenarioLine() + "modes: [cdd]\ndelays_ms: [50]\nperception: [maybe]\n");
  EXPECT_NE(e.find("perception[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed: on, off"), std::string::npos) << e;
  e = errorOf(scenarioLine() + "modes: [cdd]\ndelays_ms: [50]\nperception: [on, on]\n");
  EXPECT_NE(e.find("perception[1]"), std::string::npos) << e;
  e = errorOf(scenarioLine() + "modes: [cdd]\ndelays_ms: [50]\nperception: []\n");
  EXPECT_NE(e.find("perception"), std::string::npos) << e;
}

TEST(BenchSuite, ScenarioEntryWithPerception) {
  const std::string file = sourcePath("configs/scenarios/paper_table1.yaml");
  const Suite s = parseSuite("scenarios: [" + file + ", {file: " + file +
                                 ", perception: on}]\nmodes: [cdd]\ndelays_ms: [50]\ntrials: 1\n",
                             "suite_x.yaml");
  ASSERT_EQ(s.entries.size(), 2u);
  EXPECT_FALSE(s.entries[0].perception.has_value());
  EXPECT_TRUE(*s.entries[1].perception);
  const std::vector<config::Scenario> sc = {config::loadScenario(s.entries[0].file),
                                            config::loadScenario(s.entries[1].file)};
  const auto runs = expandGrid(s, sc, "/tmp/b", 0);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_FALSE(runs[0].overrides.perception.has_value());
  EXPECT_EQ(runs[0].run_dir, "/tmp/b/runs/paper_table1/cdd/delay_50ms/trial_0");
  EXPECT_TRUE(*runs[1].overrides.perception);
  EXPECT_EQ(runs[1].run_dir, "/tmp/b/runs/paper_table1/cdd/delay_50ms/perception_on/trial_0");

  std::string e = errorOf("scenarios: [{file: " + file +
                          ", perception: on}]\nmodes: [cdd]\n"
                          "delays_ms: [50]\nperception: [off, on]\n");
  EXPECT_NE(e.find("scenarios[0].perception"), std::string::npos) << e;
  EXPECT_NE(e.find("perception axis"), std::string::npos) << e;
  e = errorOf("scenarios: [{perception: on}]\nmodes: [cdd]\ndelays_ms: [50]\n");
  EXPECT_NE(e.find("scenarios[0].file"), std::string::npos) << e;
  e = errorOf("scenarios: [{file: " + file +
              ", perception: yes}]\nmodes: [cdd]\ndelays_ms: [50]\n");
  EXPECT_NE(e.find("scenarios[0].perception"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed: off, on"), std::string::npos) << e;
}

TEST(BenchSuite, ScenarioEntryWithModesAndTrials) {
  const std::string table1 = sourcePath("configs/scenarios/paper_table1.yaml");
  const std::string circle = sourcePath("configs/scenarios/circle10.yaml");
  const Suite s = parseSuite("scenarios: [" + table1 + ", {file: " + circle +
                                 ", modes: [all], trials: 2}]\nmodes: [none, cdd]\n"
                                 "delays_ms: [50, 100]\ntrials: 3\n",
                             "suite_x.yaml");
  const std::vector<config::Scenario> sc = {config::loadScenario(s.entries[0].file),
                                            config::loadScenario(s.entries[1].file)};
  const auto runs = expandGrid(s, sc, "/tmp/b", 0);
  // table1: 2 delays x 2 modes x 3 trials; circle10: 2 delays x 1 mode x 2 trials.
  ASSERT_EQ(runs.size(), 12u + 4u);
  int circle_runs = 0;
  for (const auto& r : runs) {
    if (r.scenario != "circle10") continue;
    ++circle_runs;
    EXPECT_EQ(r.mode, swarm::DelayMode::kAll);
    EXPECT_LT(r.trial, 2);
  }
  EXPECT_EQ(circle_runs, 4);
  // --trials replaces the suite's count and caps the entry's.
  EXPECT_EQ(expandGrid(s, sc, "/tmp/b", 1).size(), 4u + 2u);
  EXPECT_EQ(expandGrid(s, sc, "/tmp/b", 5).size(), 20u + 4u);

  std::string e = errorOf("scenarios: [{file: " + circle +
                          ", modes: [fast]}]\nmodes: [cdd]\ndelays_ms: [50]\n");
  EXPECT_NE(e.find("scenarios[0].modes[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed: none, all, cdd"), std::string::npos) << e;
  e = errorOf("scenarios: [{file: " + circle + ", trials: 0}]\nmodes: [cdd]\ndelays_ms: [50]\n");
  EXPECT_NE(e.find("trials"), std::string::npos) << e;
}

TEST(BenchSuite, PinnedEntriesHaveTheirOwnNameSeedsDelaysAndSettings) {
  // The golden set's shape: one file twice, under two names, with a stage removed in one.
  const std::string file = sourcePath("configs/scenarios/scale_10.yaml");
  const Suite s = parseSuite(
      "scenarios:\n"
      "  - {file: " + file + ", name: kept, seed: 7, map_seed: 6, delays_ms: [50]}\n"
      "  - {file: " + file + ", name: lost, seed: 7, map_seed: 6, delays_ms: [50],\n"
      "     set: ['planner.candidates=[straight, topo, peer_detours, waiting]']}\n"
      "modes: [cdd]\ndelays_ms: [100, 200]\ntrials: 2\nvary_map_seed: false\n",
      "golden_x.yaml");
  ASSERT_EQ(s.entries.size(), 2u);
  const std::vector<config::Scenario> sc = loadScenarios(s);
  EXPECT_EQ(sc[0].name, "kept");
  EXPECT_EQ(sc[1].name, "lost");
  EXPECT_TRUE(sc[0].planner.pipeline.has(planner::CandidateSource::kCommittedWay));
  EXPECT_FALSE(sc[1].planner.pipeline.has(planner::CandidateSource::kCommittedWay));
  const auto runs = expandGrid(s, sc, "/tmp/b", 0);
  ASSERT_EQ(runs.size(), 4u);  // 2 entries x their 1 delay x 1 mode x 2 trials
  EXPECT_EQ(*runs[0].overrides.seed, 7u);
  EXPECT_EQ(*runs[1].overrides.seed, 8u);
  EXPECT_EQ(*runs[1].overrides.map_seed, 6u);  // vary_map_seed false: the pinned forest
  EXPECT_DOUBLE_EQ(*runs[0].overrides.delay_ms, 50.0);
  EXPECT_EQ(runs[2].run_dir, "/tmp/b/runs/lost/cdd/delay_50ms/trial_0");

  // Unnamed, the same file twice is still refused; a bad setting names its entry.
  std::string e = errorOf("scenarios: [" + file + ", {file: " + file + ", seed: 3}]\n"
                          "modes: [cdd]\ndelays_ms: [50]\n");
  EXPECT_NE(e.find("scenarios[1]"), std::string::npos) << e;
  const Suite bad = parseSuite("scenarios: [{file: " + file +
                                   ", set: ['planner.candidates=[warp]']}]\nmodes: [cdd]\n"
                                   "delays_ms: [50]\n",
                               "golden_bad.yaml");
  try {
    (void)loadScenarios(bad);
    ADD_FAILURE() << "a bad setting loaded";
  } catch (const config::ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find("golden_bad.yaml: scenarios[0].set[0]"),
              std::string::npos)
        << err.what();
  }
  e = errorOf("scenarios: [{file: " + file + ", delays_ms: [50]}]\nmodes: [cdd]\n"
              "delays_ms: [50]\ndelta_dc_ms: [100]\n");
  EXPECT_NE(e.find("scenarios[0].delays_ms"), std::string::npos) << e;
}

TEST(BenchSuite, EveryShippedSuiteLoadsAndExpands) {
  int suites = 0;
  for (const auto& f : std::filesystem::directory_iterator(sourcePath("configs/bench"))) {
    if (f.path().extension() != ".yaml") continue;
    SCOPED_TRACE(f.path().string());
    const Suite s = loadSuite(f.path().string());
    const std::vector<config::Scenario> sc = loadScenarios(s);
    EXPECT_FALSE(expandGrid(s, sc, "/tmp/b", 0).empty());
    ++suites;
  }
  EXPECT_GE(suites, 10);
}

}  // namespace
}  // namespace swarmplan::bench
