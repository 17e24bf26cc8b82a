// The `sim` command's flags, flown through the CLI: --threads, --perception, --mode and
// --delay-ms (the in-process flights of the same scenes are in parallel_sim_test.cc,
// perception_swarm_test.cc and swarm_sim_test.cc).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_test_util.h"
#include "sim_scenes.h"

namespace swarmplan {
namespace {

using testing::kHeadOn;
using testing::kPillars;
using testing::readAll;

TEST(CliParams, SetChangesTheRunAndABadSettingExitsTwoBeforeWriting) {
  const std::string dir = testing::tempDir("cli_set");
  const std::string scen = testing::sourcePath("configs/scenarios/paper_table1.yaml");
  // Without the straight candidate, Topo-PRM runs on every replan: the summary records the
  // same drones, flown through the set key.
  const auto ok = testing::runCli("sim " + scen +
                                  " --compute fixed --time-limit-s 1 --no-states --set "
                                  "planner.candidates=[topo] --set delay_check.mode=all --out " +
                                  dir + "/run");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_EQ(nlohmann::json::parse(readAll(dir + "/run/summary.json"))["mode"], "all");
  const auto bad =
      testing::runCli("sim " + scen + " --set planner.candidates=[teleport] --out " + dir + "/bad");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("'teleport' is not allowed"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad"));
  const auto unknown = testing::runCli("sim " + scen + " --set agent.speed=3 --out " + dir + "/u");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("no parameter agent.speed"), std::string::npos) << unknown.output;
  const auto camera =
      testing::runCli("sim " + scen + " --set perception.camera.fov_deg=190 --out " + dir + "/c");
  EXPECT_EQ(camera.exit_code, 2);
  EXPECT_NE(camera.output.find("perception.camera.fov_deg: 190 is out of range"), std::string::npos)
      << camera.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/c"));
  // `params --markdown` is the committed reference.
  const auto md = testing::runCli("params --markdown");
  ASSERT_EQ(md.exit_code, 0);
  EXPECT_EQ(md.output, readAll(testing::sourcePath("docs/parameters.md")));
}

TEST(ParallelSim, CliThreadsFlag) {
  const std::string dir = testing::tempDir("par_cli");
  const std::string scen = testing::sourcePath("configs/scenarios/paper_table1.yaml");
  const auto r = testing::runCli("sim " + scen +
                                 " --compute fixed --time-limit-s 1 --threads 2 "
                                 "--no-states --out " +
                                 dir + "/run");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 threads"), std::string::npos) << r.output;
  EXPECT_EQ(nlohmann::json::parse(readAll(dir + "/run/summary.json"))["threads"], 2);
  EXPECT_EQ(testing::runCli("sim " + scen + " --threads 0 --out " + dir + "/x").exit_code, 2);
  const auto help = testing::runCli("bench --help");
  EXPECT_NE(help.output.find("--threads"), std::string::npos) << help.output;
}

TEST(PerceptionSwarm, CliPerceptionOverride) {
  const std::string dir = testing::tempDir("cli_perception");
  const std::string scen = dir + "/pillars.yaml";
  std::ofstream(scen) << kPillars;
  const auto off =
      testing::runCli("sim " + scen + " --perception off --no-states --out " + dir + "/off");
  ASSERT_EQ(off.exit_code, 0) << off.output;
  EXPECT_NE(off.output.find("perception off"), std::string::npos) << off.output;
  std::ifstream in(dir + "/off/summary.json");
  EXPECT_FALSE(nlohmann::json::parse(in)["perception"]["enabled"].get<bool>());
  const auto on =
      testing::runCli("sim " + scen + " --perception on --no-states --out " + dir + "/on");
  ASSERT_EQ(on.exit_code, 0) << on.output;
  EXPECT_NE(on.output.find("perception: "), std::string::npos) << on.output;
  EXPECT_GT(std::filesystem::file_size(dir + "/on/perception_map.png"), 1000u);
  EXPECT_FALSE(std::filesystem::exists(dir + "/off/perception_map.png"));
  EXPECT_EQ(testing::runCli("sim " + scen + " --perception maybe --out " + dir + "/x").exit_code,
            2);
}

TEST(SwarmSim, CliSimWritesEveryOutputAndRejectsBadFlags) {
  const std::string dir = testing::tempDir("cli_sim");
  const std::string scen = dir + "/head_on.yaml";
  std::ofstream(scen) << kHeadOn;
  const auto r =
      testing::runCli("sim " + scen + " --mode all --delay-ms 20 --seed 4 --out " + dir + "/run");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f :
       {"summary.json", "states.csv", "trajectories.jsonl", "map.json", "flight.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/run/" + f)) << f;
  }
  EXPECT_EQ(testing::runCli("sim " + scen + " --mode fast --out " + dir + "/x").exit_code, 2);
  EXPECT_EQ(testing::runCli("sim " + scen + " --delay-ms -5 --out " + dir + "/x").exit_code, 2);
  EXPECT_EQ(testing::runCli("sim --help").exit_code, 0);
}

}  // namespace
}  // namespace swarmplan
