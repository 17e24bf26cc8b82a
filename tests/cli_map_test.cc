#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"

namespace swarmplan {
namespace {

using testing::runCli;
using testing::sourcePath;
using testing::tempDir;

TEST(CliMap, WritesMapJsonAndPng) {
  const std::string out = tempDir("cli_map");
  const auto r =
      runCli("map " + sourcePath("configs/scenarios/paper_table1.yaml") + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out + "/map.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("obstacles").size(), 150u);
  EXPECT_DOUBLE_EQ(j.at("resolution").get<double>(), 0.2);
  EXPECT_EQ(j.at("bounds").at("max").at(0).get<double>(), 20.0);
  int boxes = 0, cylinders = 0;
  for (const auto& o : j.at("obstacles")) {
    (o.at("type") == "box" ? boxes : cylinders)++;
  }
  EXPECT_EQ(boxes, 100);
  EXPECT_EQ(cylinders, 50);
  EXPECT_GT(std::filesystem::file_size(out + "/map.png"), 1000u);
  std::ifstream run(out + "/run.json");
  EXPECT_TRUE(nlohmann::json::parse(run).contains("git_commit"));
}

TEST(CliMap, SameSeedSameMapJson) {
  const std::string a = tempDir("cli_map_a"), b = tempDir("cli_map_b");
  const std::string scen = sourcePath("configs/scenarios/paper_table1.yaml");
  ASSERT_EQ(runCli("map " + scen + " --out " + a).exit_code, 0);
  ASSERT_EQ(runCli("map " + scen + " --out " + b).exit_code, 0);
  std::ifstream ia(a + "/map.json"), ib(b + "/map.json");
  const std::string sa((std::istreambuf_iterator<char>(ia)), {}),
      sb((std::istreambuf_iterator<char>(ib)), {});
  EXPECT_FALSE(sa.empty());
  EXPECT_EQ(sa, sb);
}

TEST(CliMap, BadConfigExitsTwoWithMessage) {
  const std::string dir = tempDir("cli_bad");
  const std::string path = dir + "/bad.yaml";
  std::ofstream(path) << "vehicle: {v_max_mps: -2}\nagents: [{start: [0,0,1], goal: [1,1,1]}]\n";
  const auto r = runCli("map " + path + " --out " + dir + "/out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("vehicle.v_max_mps"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("terminate"), std::string::npos) << r.output;
}

TEST(CliMap, MissingFileAndBadFlagsExitTwo) {
  EXPECT_EQ(runCli("map /nonexistent.yaml --out /tmp/x").exit_code, 2);
  EXPECT_EQ(runCli("map").exit_code, 2);
  EXPECT_EQ(runCli("nosuchcommand").exit_code, 2);
}

TEST(CliMap, HelpDescribesOptions) {
  const auto top = runCli("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.output.find("map"), std::string::npos);
  const auto r = runCli("map --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("--out"), std::string::npos);
  EXPECT_NE(r.output.find("--px-per-m"), std::string::npos);
}

}  // namespace
}  // namespace swarmplan
