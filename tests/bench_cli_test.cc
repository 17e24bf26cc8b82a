#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_test_util.h"

namespace swarmplan {
namespace {

using testing::runCli;
using testing::tempDir;

int lineCount(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

/// A 2-drone circle swap (no obstacles) and a suite flying it in 2 modes x 2 delays x 2 trials.
std::string writeTinySuite(const std::string& dir) {
  std::ofstream(dir + "/tiny_circle.yaml")
      << "name: tiny_circle\n"
         "map: {bounds: {min: [-4, -4, 0], max: [4, 4, 2]}, resolution_m: 0.2}\n"
         "agents: {circle: {count: 2, radius_m: 2.5, z_m: 1.0}}\n"
         "simulation: {time_limit_s: 12, compute_model: fixed, log_rate_hz: 20}\n";
  std::ofstream(dir + "/tiny.yaml") << "name: tiny\n"
                                       "scenarios: [tiny_circle.yaml]\n"
                                       "modes: [none, cdd]\n"
                                       "delays_ms: [0, 50]\n"
                                       "trials: 2\n"
                                       "compute: fixed\n";
  return dir + "/tiny.yaml";
}

TEST(BenchCli, TinySuiteRunsResumesAndAggregates) {
  const std::string dir = tempDir("bench_cli");
  const std::string suite = writeTinySuite(dir);
  const std::string out = dir + "/out";
  const auto first = runCli("bench " + suite + " --out " + out + " --jobs 2");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("[8/8]"), std::string::npos) << first.output;
  EXPECT_NE(first.output.find("tiny tiny_circle cdd 50ms trial 1"), std::string::npos)
      << first.output;
  EXPECT_EQ(lineCount(out + "/results.csv"), 1 + 8);
  EXPECT_TRUE(
      std::filesystem::exists(out + "/runs/tiny_circle/cdd/delay_50ms/trial_1/summary.json"));
  // write_states: sample -> states.csv for trial 0 of each cell only.
  EXPECT_TRUE(std::filesystem::exists(out + "/runs/tiny_circle/cdd/delay_50ms/trial_0/states.csv"));
  EXPECT_FALSE(
      std::filesystem::exists(out + "/runs/tiny_circle/cdd/delay_50ms/trial_1/states.csv"));
  EXPECT_TRUE(std::filesystem::exists(out + "/suite.yaml"));
  EXPECT_TRUE(std::filesystem::exists(out + "/table.md"));
  for (const char* p : {"collision_free", "stops", "travel_time", "compute", "replan_success"}) {
    EXPECT_GT(std::filesystem::file_size(out + "/plots/tiny_circle_" + p + ".png"), 1000u) << p;
  }
  std::ifstream t(out + "/table.md");
  std::stringstream table;
  table << t.rdbuf();
  EXPECT_NE(table.str().find("| 50 | cdd |"), std::string::npos) << table.str();

  // Second invocation with one more trial: the 8 finished runs are skipped, 4 new ones flown,
  // and the aggregate counts all 12.
  const auto second = runCli("bench " + suite + " --out " + out + " --jobs 2 --trials 3");
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_NE(second.output.find("8 of 12 runs already on disk"), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("flew 4 runs, skipped 8"), std::string::npos) << second.output;
  EXPECT_EQ(lineCount(out + "/results.csv"), 1 + 12);

  // --aggregate-only rebuilds the CSV from the run directories alone.
  std::filesystem::remove(out + "/results.csv");
  const auto agg = runCli("bench --aggregate-only " + out);
  ASSERT_EQ(agg.exit_code, 0) << agg.output;
  EXPECT_EQ(lineCount(out + "/results.csv"), 1 + 12);

  // Its plan-call counts are the sums over the drones of each run's summary.json.
  std::ifstream csv(out + "/results.csv");
  std::string line;
  std::getline(csv, line);
  const auto fields = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    return f;
  };
  const std::vector<std::string> header = fields(line);
  const auto col = [&](const char* name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t replans = col("replans"), failures = col("plan_failures"),
                    waiting = col("waiting_plans"), run_dir = col("run_dir");
  int rows = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> f = fields(line);
    ASSERT_GT(f.size(), run_dir);
    std::ifstream sj(out + "/" + f[run_dir] + "/summary.json");
    const nlohmann::json j = nlohmann::json::parse(sj);
    long r = 0, pf = 0, w = 0;
    for (const auto& a : j["agents"]) {
      r += a["replans"].get<long>();
      pf += a["plan_failures"].get<long>();
      w += a["waiting_plans"].get<long>();
    }
    EXPECT_EQ(std::stol(f[replans]), r) << f[run_dir];
    EXPECT_EQ(std::stol(f[failures]), pf) << f[run_dir];
    EXPECT_EQ(std::stol(f[waiting]), w) << f[run_dir];
    ++rows;
  }
  EXPECT_EQ(rows, 12);
}

TEST(BenchCli, PerceptionAxisRunsBothWaysAndGroupsByIt) {
  const std::string dir = tempDir("bench_cli_perception");
  std::ofstream(dir + "/tiny_circle.yaml")
      << "name: tiny_circle\n"
         "map: {bounds: {min: [-4, -4, 0], max: [4, 4, 2]}, resolution_m: 0.2}\n"
         "agents: {circle: {count: 2, radius_m: 2.5, z_m: 1.0}}\n"
         "simulation: {time_limit_s: 12, compute_model: fixed, log_rate_hz: 20}\n";
  std::ofstream(dir + "/tiny.yaml") << "name: tinyp\n"
                                       "scenarios: [tiny_circle.yaml]\n"
                                       "modes: [cdd]\n"
                                       "delays_ms: [50]\n"
                                       "perception: [off, on]\n"
                                       "trials: 1\n"
                                       "compute: fixed\n"
                                       "write_states: none\n";
  const std::string out = dir + "/out";
  const auto r = runCli("bench " + dir + "/tiny.yaml --out " + out + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("x 2 perception"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("tinyp tiny_circle cdd 50ms perception on trial 0"), std::string::npos)
      << r.output;
  for (const char* p : {"perception_off", "perception_on"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/runs/tiny_circle/cdd/delay_50ms/" + p +
                                        "/trial_0/summary.json"))
        << p;
  }
  // --jobs 2 and no --threads: each run flies on max(1, cores / 2) threads, recorded.
  std::ifstream run_summary(out +
                            "/runs/tiny_circle/cdd/delay_50ms/perception_on/trial_0/summary.json");
  const auto run_json = nlohmann::json::parse(run_summary);
  const int threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / 2);
  EXPECT_EQ(run_json["bench"]["threads"], threads);
  EXPECT_EQ(run_json["threads"], std::min(threads, 2));  // 2 drones: at most 2 threads
  std::ifstream csv(out + "/results.csv");
  std::string header, row_off, row_on;
  std::getline(csv, header);
  std::getline(csv, row_off);
  std::getline(csv, row_on);
  EXPECT_EQ(header.rfind("scenario,mode,perception,delay_ms,", 0), 0u) << header;
  EXPECT_EQ(row_off.rfind("tiny_circle,cdd,off,50,", 0), 0u) << row_off;
  EXPECT_EQ(row_on.rfind("tiny_circle,cdd,on,50,", 0), 0u) << row_on;
  std::ifstream t(out + "/table.md");
  std::stringstream table;
  table << t.rdbuf();
  EXPECT_NE(table.str().find("| 50 | cdd | off |"), std::string::npos) << table.str();
  EXPECT_NE(table.str().find("| 50 | cdd | on |"), std::string::npos) << table.str();
}

TEST(BenchCli, BadSuiteExitsTwoNamingFileAndKey) {
  const std::string dir = tempDir("bench_cli_bad");
  std::ofstream(dir + "/bad.yaml") << "scenarios: []\nmodes: [cdd]\ndelays_ms: [50]\n";
  const auto r = runCli("bench " + dir + "/bad.yaml --out " + dir + "/out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("scenarios"), std::string::npos) << r.output;
  EXPECT_EQ(runCli("bench --out " + dir + "/out").exit_code, 2);
  EXPECT_EQ(runCli("bench --aggregate-only " + dir + "/missing").exit_code, 2);
}

}  // namespace
}  // namespace swarmplan
