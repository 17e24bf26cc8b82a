// Bad input is refused before anything runs, with FILE:LINE: KEY: what is wrong (allowed: ...) and
// exit status 2: duplicate keys, second YAML documents, names that are not printable UTF-8,
// absurd map bounds, maps too large for memory, oversized bench grids and repeated axis values.
// Names only become paths through safePathComponent.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "cli_test_util.h"
#include "swarmplan/bench/grid.h"
#include "swarmplan/bench/suite.h"
#include "swarmplan/common/safe_path.h"
#include "swarmplan/config/scenario_loader.h"

namespace swarmplan::testing {
namespace {

namespace fs = std::filesystem;

const std::string kAgents = R"(agents:
  - {start: [1, 1, 1], goal: [9, 9, 1]}
)";
const std::string kBounds = "map:\n  bounds: {min: [0, 0, 0], max: [10, 10, 2]}\n";

/// The ConfigError message of parseScenario (fails the test when none is thrown).
std::string scenarioError(const std::string& yaml) {
  try {
    (void)config::parseScenario(yaml, "bad.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << yaml;
  return "";
}

std::string suiteError(const std::string& yaml) {
  try {
    (void)bench::parseSuite(yaml, "suite.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << yaml;
  return "";
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

TEST(BadInput, DuplicateKeysNameFileLineAndKey) {
  EXPECT_EQ(scenarioError("name: a\nname: b\n" + kBounds + kAgents),
            "bad.yaml:2: name: duplicate key (first at line 1; allowed: each key once per "
            "mapping)");
  const std::string nested = scenarioError(
      "map:\n  bounds: {min: [0, 0, 0], max: [10, 10, 2]}\n  resolution_m: 0.2\n"
      "  resolution_m: 0.1\n" +
      kAgents);
  EXPECT_NE(nested.find("bad.yaml:4: map.resolution_m: duplicate key (first at line 3"),
            std::string::npos)
      << nested;
  const std::string in_list = scenarioError(
      kBounds + "agents:\n  - {start: [1, 1, 1], goal: [9, 9, 1], goal: [8, 8, 1]}\n");
  EXPECT_NE(in_list.find("bad.yaml:4: agents[0].goal: duplicate key (first at line 4"),
            std::string::npos)
      << in_list;
}

TEST(BadInput, SecondDocumentIsAnError) {
  EXPECT_EQ(scenarioError(kBounds + kAgents + "---\nname: other\n"),
            "bad.yaml:5: a second YAML document starts here (allowed: one document per file)");
  // A document marker before the first document is fine.
  EXPECT_NO_THROW((void)config::parseScenario("---\n" + kBounds + kAgents, "ok.yaml"));
}

/// ConfigError message of parseScenario in a child process that SIGALRM ends after 3 s, so a
/// regression (yaml-cpp's LoadAll looping for ever) fails the test instead of hanging it.
void expectScenarioErrorWithin3s(const std::string& yaml, const std::string& expected) {
  EXPECT_EXIT(
      {
        alarm(3);
        try {
          (void)config::parseScenario(yaml, "bad.yaml");
        } catch (const config::ConfigError& e) {
          std::fprintf(stderr, "got: %s\n", e.what());
          _exit(std::string(e.what()) == expected ? 0 : 1);
        }
        _exit(2);
      },
      ::testing::ExitedWithCode(0), "")
      << "expected: " << expected;
}

// A ',', ']' or '}' where no value can start made YAML::LoadAll (yaml-cpp 0.7) return a null
// document for ever without consuming it: the loader hung with memory growing (found by
// fuzz_scenario_loader and fuzz_bench_suite, the input below is the loader's timeout artifact).
TEST(BadInput, StrayFlowIndicatorIsASyntaxErrorNotAHang) {
  expectScenarioErrorWithin3s(
      "# RMADER's benchmark (Kondo et al.): 10 drones evenly sp, radius_m: 10.0\n"
      ", z_m: 1.0, center: [0, 0]}\nnetwork:\n  delay_ms: 50\nplanner:\n"
      "  mode: {count: 10, radius_m: 10.0\n, z_m: 1.0, center: [0, 0]}\ned\n",
      "bad.yaml:2: YAML syntax error: unexpected ',' at column 1 (no value starts with it here)");
  expectScenarioErrorWithin3s(
      ",\n",
      "bad.yaml:1: YAML syntax error: unexpected ',' at column 1 (no value starts with it "
      "here)");
  // After a complete first document (a list), the stuck token still gets its own message.
  expectScenarioErrorWithin3s(
      "- [1, 2]\n- 3\n,\n",
      "bad.yaml:3: YAML syntax error: unexpected ',' at column 1 (no value starts with it here)");
  // The bench suite reads its YAML the same way.
  EXPECT_EXIT(
      {
        alarm(3);
        try {
          (void)bench::parseSuite("# a suite\n  , modes: [cdd]\n", "suite.yaml");
        } catch (const config::ConfigError& e) {
          std::fprintf(stderr, "got: %s\n", e.what());
          _exit(std::string(e.what()) ==
                        "suite.yaml:2: YAML syntax error: unexpected ',' at column 3 (no value "
                        "starts with it here)"
                    ? 0
                    : 1);
        }
        _exit(2);
      },
      ::testing::ExitedWithCode(0), "");
}

// A complex key ("? ...") is a ConfigError with file and line, not yaml-cpp's bad conversion
// (found by fuzz_scenario_loader: the CLI printed "yaml-cpp: error ...: bad conversion", exit 1).
TEST(BadInput, ComplexKeyIsAConfigError) {
  EXPECT_EQ(scenarioError(kBounds + kAgents + "? [a, b]\n: 1\n"),
            "bad.yaml:5: (top level): a key is a list (allowed: names)");
  EXPECT_EQ(scenarioError("map:\n  bounds: {min: [0, 0, 0], max: [10, 10, 2]}\n  ? {r: 1}\n"
                          "  : 2\n" +
                          kAgents),
            "bad.yaml:3: map: a key is a mapping (allowed: names)");
  const std::string dir = tempDir("bad_input_complex_key");
  writeText(dir + "/s.yaml", kBounds + kAgents);
  EXPECT_EQ(
      suiteError("scenarios: [" + dir + "/s.yaml]\nmodes: [cdd]\ndelays_ms: [50]\n? [x]\n: 1\n"),
      "suite.yaml:4: (top level): a key is a list (allowed: names)");
}

// A scenario path the system cannot look up (a component over NAME_MAX) is a ConfigError of that
// entry, not std::filesystem's exception (found by fuzz_bench_suite).
TEST(BadInput, SuiteScenarioNameTooLongIsAConfigError) {
  const std::string name(300, 'a');
  EXPECT_EQ(suiteError("scenarios: [" + name + ".yaml]\nmodes: [cdd]\ndelays_ms: [50]\n"),
            "suite.yaml:1: scenarios[0]: '" + name +
                ".yaml' cannot be looked up: File name too long (allowed: a readable scenario "
                "file)");
  EXPECT_EQ(suiteError("scenarios:\n  - {file: /" + name + "}\nmodes: [cdd]\ndelays_ms: [50]\n"),
            "suite.yaml:2: scenarios[0].file: '/" + name +
                "' cannot be looked up: File name too long (allowed: a readable scenario file)");
}

TEST(BadInput, SuiteDuplicatesAreErrors) {
  const std::string dir = tempDir("bad_input_suite");
  writeText(dir + "/s.yaml", kBounds + kAgents);
  const std::string scen = "scenarios: [" + dir + "/s.yaml]\n";
  EXPECT_EQ(suiteError(scen + "modes: [cdd]\ndelays_ms: [50]\nmodes: [all]\n"),
            "suite.yaml:4: modes: duplicate key (first at line 2; allowed: each key once per "
            "mapping)");
  EXPECT_EQ(suiteError(scen + "modes: [cdd]\ndelays_ms: [50]\n---\ntrials: 3\n"),
            "suite.yaml:4: a second YAML document starts here (allowed: one document per file)");
  EXPECT_EQ(suiteError("name: \"\xff\"\n" + scen + "modes: [cdd]\ndelays_ms: [50]\n"),
            "suite.yaml:1: name: is not valid UTF-8 (allowed: UTF-8 text)");
  EXPECT_EQ(suiteError("scenarios: [\"\xfe.yaml\"]\nmodes: [cdd]\ndelays_ms: [50]\n"),
            "suite.yaml:1: scenarios[0]: is not valid UTF-8 (allowed: UTF-8 text)");
  EXPECT_EQ(suiteError(scen + "modes: [cdd]\ndelays_ms: [20, 50, 50.0]\n"),
            "suite.yaml:3: delays_ms[2]: 50 ms twice (allowed: each delay once)");
  const std::string twice = suiteError("scenarios: [" + dir + "/s.yaml, " + dir +
                                       "/s.yaml]\nmodes: [cdd]\ndelays_ms: [50]\n");
  EXPECT_NE(twice.find("suite.yaml:1: scenarios[1]: '" + dir + "/s.yaml' is already scenarios[0]"),
            std::string::npos)
      << twice;
}

TEST(BadInput, BenchGridIsCapped) {
  const std::string dir = tempDir("bad_input_grid");
  writeText(dir + "/s.yaml", kBounds + kAgents);
  const bench::Suite suite =
      bench::parseSuite("scenarios: [" + dir +
                            "/s.yaml]\nmodes: [none, all, cdd]\ndelays_ms: [0, 10, 20, 30, 40, "
                            "50, 60, 70, 80, 90]\ntrials: 100000\n",
                        "suite.yaml");
  const std::vector<config::Scenario> scenarios = {config::loadScenario(dir + "/s.yaml")};
  try {
    (void)bench::expandGrid(suite, scenarios, dir + "/out", 0);
    FAIL() << "a 3-million-run grid was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "suite.yaml: the grid has 3000000 runs (1 scenarios x their delays x their modes x 1 "
              "perception x their trials) (allowed: at most 100000 runs; split the suite or "
              "lower trials)");
  }
  EXPECT_EQ(bench::expandGrid(suite, scenarios, dir + "/out", 1000).size(), 30000u);
}

TEST(BadInput, NamesMustBePrintableUtf8) {
  EXPECT_EQ(scenarioError("name: \"\xff\xfe\"\n" + kBounds + kAgents),
            "bad.yaml:1: name: is not valid UTF-8 (allowed: UTF-8 text)");
  EXPECT_EQ(scenarioError("name: \"a\\tb\"\n" + kBounds + kAgents),
            "bad.yaml:1: name: contains the control character 0x09 (allowed: printable UTF-8 "
            "text)");
  EXPECT_NE(scenarioError("name: ''\n" + kBounds + kAgents).find("bad.yaml:1: name:"),
            std::string::npos);
  // UTF-8 text is fine, and so is a name that only becomes a safe path later.
  EXPECT_EQ(config::parseScenario("name: Wald ü 森\n" + kBounds + kAgents, "x.yaml").name,
            "Wald ü 森");
  EXPECT_EQ(config::parseScenario("name: ../up\n" + kBounds + kAgents, "x.yaml").name, "../up");
}

TEST(BadInput, SafePathComponentMapsEverythingDangerous) {
  EXPECT_EQ(safePathComponent("paper_table1"), "paper_table1");
  EXPECT_EQ(safePathComponent("Wald ü 森"), "Wald ü 森");
  EXPECT_EQ(safePathComponent(".."), "_.");
  EXPECT_EQ(safePathComponent("."), "_");
  EXPECT_EQ(safePathComponent("../../etc"), "_._.._etc");
  EXPECT_EQ(safePathComponent("/abs/path"), "_abs_path");
  EXPECT_EQ(safePathComponent("a\\b"), "a_b");
  EXPECT_EQ(safePathComponent("a\nb\x7f"), "a_b_");
  EXPECT_EQ(safePathComponent("\xff\xfe"), "__");
  EXPECT_EQ(safePathComponent("\xc0\xaf"), "__") << "overlong '/'";
  EXPECT_EQ(safePathComponent(""), "_");
  EXPECT_EQ(safePathComponent(std::string(500, 'x')).size(), 200u);
  EXPECT_TRUE(isValidUtf8("Wald ü 森 🚁"));
  EXPECT_FALSE(isValidUtf8("\xed\xa0\x80")) << "surrogate";
  EXPECT_FALSE(isValidUtf8("\xe2\x82")) << "truncated";
  // Run directories use it.
  EXPECT_EQ(bench::runDir("out", "../../x", swarm::DelayMode::kCdd, 50, 0),
            "out/runs/_._.._x/cdd/delay_50ms/trial_0");
}

TEST(BadInput, MapBoundsMustBeFiniteAndSane) {
  EXPECT_EQ(scenarioError("map:\n  bounds: {min: [-1e308, -1e308, 0], max: [1e308, 1e308, 2]}\n" +
                          kAgents),
            "bad.yaml:2: map.bounds.min: [-1e+308, -1e+308, 0] has an entry out of range "
            "(allowed: every entry in [-100000, 100000])");
  EXPECT_NE(scenarioError("map:\n  bounds: {min: [0, 0, 0], max: [.inf, 10, 2]}\n" + kAgents)
                .find("bad.yaml:2: map.bounds.max: expected a finite number"),
            std::string::npos);
  EXPECT_NE(scenarioError(kBounds +
                          "  obstacles:\n    - {type: box, min: [0, 0, 0], max: [1e200, 1, 1]}\n" +
                          kAgents)
                .find("bad.yaml:4: map.obstacles[0].max: [1e+200, 1, 1] has an entry out of "
                      "range"),
            std::string::npos);
}

TEST(BadInput, MapMemoryIsCappedBeforeAllocating) {
  // 120 x 120 x 4 m at 0.05 m: 460.8 million voxels, 6 GiB of grids (died of bad_alloc).
  EXPECT_EQ(
      scenarioError("map:\n  bounds: {min: [-60, -60, 0], max: [60, 60, 4]}\n"
                    "  resolution_m: 0.05\n" +
                    std::string("agents:\n  - {start: [1, 1, 1], goal: [9, 9, 1]}\n")),
      "bad.yaml:3: map.resolution_m: 0.05 m over the bounds 120 x 120 x 4 m is 460800000 voxels: "
      "the maps would take about 6.0 GiB (14 bytes per voxel) (allowed: at most 2 GiB; use a "
      "coarser map.resolution_m or smaller map.bounds)");
  // 2e5 x 2e5 m at 0.01 m (gave an internal check message): also refused at load.
  const std::string huge = scenarioError(
      "map:\n  bounds: {min: [-1e5, -1e5, 0], max: [1e5, 1e5, 2]}\n  resolution_m: 0.01\n" +
      kAgents);
  EXPECT_NE(huge.find("bad.yaml:3: map.resolution_m:"), std::string::npos) << huge;
  EXPECT_EQ(huge.find("check '"), std::string::npos) << huge;
  // Perception multiplies the maps by the drones: the per-drone fused maps count too.
  const std::string per = scenarioError(
      "map:\n  bounds: {min: [0, 0, 0], max: [100, 100, 4]}\n  resolution_m: 0.1\n"
      "perception: on\nagents: {circle: {count: 20, radius_m: 40, center: [50, 50], z_m: 1}}\n");
  EXPECT_NE(per.find("+ 24 per drone with perception"), std::string::npos) << per;
}

TEST(BadInput, VeryWideMapStillGetsItsPicture) {
  // 200 km x 10 m at 5 m is a small grid, but at 25 px/m its picture (5 million px wide) is beyond
  // Cairo's limit: the run used to fail after flying. The picture's scale is bounded instead.
  const std::string dir = tempDir("bad_input_wide");
  writeText(dir + "/wide.yaml",
            "map: {bounds: {min: [-1e5, -5, 0], max: [1e5, 5, 2]}, resolution_m: 5}\n"
            "agents:\n  - {start: [1, 1, 1], goal: [9, 1, 1]}\nsimulation: {time_limit_s: 2}\n");
  const CliResult r = runCli("sim " + dir + "/wide.yaml --out " + dir + "/run --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir + "/run/flight.png"));
  EXPECT_TRUE(fs::exists(dir + "/run/summary.json"));
}

TEST(BadInput, PerceptionOverrideRespectsTheMemoryCap) {
  // Fine without perception (40 M voxels, 0.5 GiB); 20 fused maps on top would be 18 GiB.
  const std::string dir = tempDir("bad_input_perception_cap");
  writeText(dir + "/big.yaml",
            "map:\n  bounds: {min: [0, 0, 0], max: [100, 100, 4]}\n  resolution_m: 0.1\n"
            "agents: {circle: {count: 20, radius_m: 40, center: [50, 50], z_m: 1}}\n");
  const CliResult r =
      runCli("sim " + dir + "/big.yaml --perception on --out " + dir + "/run --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(dir + "/big.yaml: map.resolution_m: with perception on, the maps of 20 "
                                "drones would take about"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir + "/run"));
}

TEST(BadInput, CliExitsTwoBeforeWritingAnything) {
  const std::string dir = tempDir("bad_input_cli");
  const std::map<std::string, std::string> files = {
      {"dup.yaml", "name: a\nname: b\n" + kBounds + kAgents},
      {"two.yaml", kBounds + kAgents + "---\nname: x\n"},
      {"utf.yaml", "name: \"\xff\"\n" + kBounds + kAgents},
      {"bounds.yaml",
       "map:\n  bounds: {min: [-1e308, -1e308, 0], max: [1e308, 1e308, 2]}\n" + kAgents},
      {"alloc.yaml",
       "map:\n  bounds: {min: [-60, -60, 0], max: [60, 60, 4]}\n  resolution_m: 0.05\n" + kAgents},
  };
  for (const auto& [name, text] : files) {
    writeText(dir + "/" + name, text);
    for (const std::string cmd : {"sim", "map", "plan"}) {
      const CliResult r =
          runCli(cmd + " " + dir + "/" + name + " --out " + dir + "/out_" + name + "_" + cmd);
      EXPECT_EQ(r.exit_code, 2) << cmd << " " << name << "\n" << r.output;
      EXPECT_NE(r.output.find(dir + "/" + name + ":"), std::string::npos) << r.output;
      EXPECT_EQ(r.output.find("check '"), std::string::npos) << "internal check: " << r.output;
      EXPECT_FALSE(fs::exists(dir + "/out_" + name + "_" + cmd)) << cmd << " " << name;
    }
  }
}

TEST(BadInput, BenchNameCannotLeaveTheOutputDirectory) {
  const std::string dir = tempDir("bad_input_bench_name");
  writeText(dir + "/evil.yaml",
            "name: ../../escaped\n" + kBounds + kAgents + "simulation: {time_limit_s: 0.5}\n");
  writeText(dir + "/suite.yaml",
            "scenarios: [evil.yaml]\nmodes: [none]\ndelays_ms: [0]\ntrials: 1\ncompute: fixed\n");
  fs::create_directories(dir + "/a/b");
  const CliResult r = runCli("bench " + dir + "/suite.yaml --out " + dir + "/a/b/out --jobs 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Everything under --out, nothing beside it.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir + "/a"), fs::directory_iterator{}), 1);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir + "/a/b"), fs::directory_iterator{}), 1);
  EXPECT_FALSE(fs::exists(dir + "/escaped"));
  EXPECT_TRUE(fs::exists(dir + "/a/b/out/runs/_._.._escaped/none/delay_0ms/trial_0/summary.json"));
  EXPECT_TRUE(fs::exists(dir + "/a/b/out/scenarios/_._.._escaped.yaml"));
}

TEST(BadInput, BoundedInputThroughTheCli) {
  const std::string dir = tempDir("bad_input_bounded");
  // A directory as the scenario, and as the suite.
  CliResult r = runCli("sim " + dir + " --out " + dir + "/o1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(dir + ": is a directory (expected a scenario YAML file)"),
            std::string::npos)
      << r.output;
  r = runCli("bench " + dir + " --out " + dir + "/o2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(": is a directory (expected a suite YAML file)"), std::string::npos)
      << r.output;
  // 9 MiB of comments: over the 8 MiB cap before parsing; --max-input-mb, before or after the
  // subcommand, raises it (and the file is then refused for what it says).
  writeText(dir + "/padded.yaml", std::string(9 << 20, '#') + "\n" + kBounds + kAgents);
  r = runCli("sim " + dir + "/padded.yaml --out " + dir + "/o3");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bytes is over the input size cap of 8388608 bytes"), std::string::npos)
      << r.output;
  for (const std::string cmd : {"--max-input-mb 16 map " + dir + "/padded.yaml --out " + dir + "/o4",
                                "map " + dir + "/padded.yaml --out " + dir + "/o5 --max-input-mb 16"}) {
    r = runCli(cmd);
    EXPECT_EQ(r.exit_code, 0) << cmd << "\n" << r.output;
  }
  EXPECT_EQ(runCli("sim " + dir + "/padded.yaml --max-input-mb 0").exit_code, 2);
  // A null value names its key; deep nesting its line and column; a huge list the node cap.
  writeText(dir + "/null.yaml", kBounds + kAgents + "simulation:\n  time_limit_s: null\n");
  r = runCli("sim " + dir + "/null.yaml --out " + dir + "/o6");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("null.yaml:6: simulation.time_limit_s: is null"), std::string::npos)
      << r.output;
  writeText(dir + "/deep.yaml", "a: " + std::string(5000, '[') + std::string(5000, ']') + "\n");
  r = runCli("sim " + dir + "/deep.yaml --out " + dir + "/o7");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("deep.yaml:1:67: nested deeper than 64 levels"), std::string::npos)
      << r.output;
  std::string list = "x: [";
  for (int i = 0; i < 300000; ++i) list += "1,";
  writeText(dir + "/many.yaml", list + "1]\n");
  r = runCli("sim " + dir + "/many.yaml --out " + dir + "/o8");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("more than 209715 YAML nodes"), std::string::npos) << r.output;
  // An inertia no rigid body has, and one the attitude loop cannot turn: refused, no internal
  // check reached, nothing written.
  for (const std::string j : {"[1e300, 1e300, 1e300]", "[0.001, 0.001, 0.5]", "[1, 1, 1]"}) {
    writeText(dir + "/inertia.yaml", kBounds + kAgents + "vehicle: {inertia_kgm2: " + j + "}\n");
    r = runCli("sim " + dir + "/inertia.yaml --out " + dir + "/o9");
    EXPECT_EQ(r.exit_code, 2) << j << "\n" << r.output;
    EXPECT_NE(r.output.find("vehicle.inertia_kgm2"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("check '"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir + "/o9"));
  }
}

}  // namespace
}  // namespace swarmplan::testing
