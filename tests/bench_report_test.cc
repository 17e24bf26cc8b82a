// table.md names every run that did not make it: runs without a result (the worker failed, with
// its error.txt, or died) and runs with a collision or a drone short of its goal, each by its
// run directory; a bench with none says nothing more.
#include "swarmplan/bench/report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_test_util.h"
#include "swarmplan/bench/results.h"

namespace swarmplan::bench {
namespace {

namespace fs = std::filesystem;

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeSummary(const fs::path& dir, bool all_reached, bool collision_free) {
  fs::create_directories(dir);
  const nlohmann::json j = {{"scenario", "s"},          {"mode", "cdd"},
                            {"delay_ms", 50.0},         {"num_agents", 2},
                            {"collision_free", collision_free},
                            {"obstacle_collision_free", true},
                            {"all_reached_goal", all_reached},
                            {"git_commit", "abc"},      {"compute_model", "fixed"},
                            {"agents", nlohmann::json::array()}};
  std::ofstream(dir / "summary.json") << j.dump();
}

fs::path freshBench(const std::string& name) {
  const fs::path root = swarmplan::testing::tempDir("bench_report_" + name);
  return root;
}

TEST(BenchReport, TableListsFailedRunsAndRunsShortOfTheGoal) {
  const fs::path root = freshBench("failed");
  const fs::path cell = root / "runs" / "s" / "cdd" / "50ms";
  writeSummary(cell / "trial_0", true, true);
  writeSummary(cell / "trial_1", false, true);
  writeSummary(cell / "trial_2", true, false);
  fs::create_directories(cell / "trial_3");
  std::ofstream(cell / "trial_3" / "error.txt") << "s.yaml: agents: at least one agent\nmore\n";
  fs::create_directories(cell / "trial_4");  // a worker that died: only hidden temporaries
  std::ofstream(cell / "trial_4" / ".states.csv.tmp.1.1") << "t";

  const std::vector<FailedRun> failed = collectFailedRuns(root.string());
  ASSERT_EQ(failed.size(), 2u);
  EXPECT_EQ(failed[0].run_dir, "runs/s/cdd/50ms/trial_3");
  EXPECT_EQ(failed[0].reason, "s.yaml: agents: at least one agent");
  EXPECT_EQ(failed[1].run_dir, "runs/s/cdd/50ms/trial_4");
  EXPECT_NE(failed[1].reason.find("the worker died"), std::string::npos);

  const ReportFiles f = writeReport(root.string(), "Benchmark t");
  EXPECT_EQ(f.runs, 3);
  const std::string table = readText(f.table_md);
  EXPECT_NE(table.find("**2 more run(s) failed and are in no row below**"), std::string::npos)
      << table;
  EXPECT_NE(table.find("## Failed runs"), std::string::npos);
  EXPECT_NE(table.find("- `runs/s/cdd/50ms/trial_3`: s.yaml: agents: at least one agent\n"),
            std::string::npos);
  EXPECT_NE(table.find("- `runs/s/cdd/50ms/trial_4`: no summary.json"), std::string::npos);
  EXPECT_NE(table.find("## Runs with a collision or a drone short of its goal\n\n2 of 3 runs"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("- `runs/s/cdd/50ms/trial_1`: not every drone at its goal\n"),
            std::string::npos);
  EXPECT_NE(table.find("- `runs/s/cdd/50ms/trial_2`: collision\n"), std::string::npos);
  EXPECT_EQ(table.find("trial_0`"), std::string::npos);
}

TEST(BenchReport, AllGoodBenchHasNoRunLists) {
  const fs::path root = freshBench("good");
  writeSummary(root / "runs" / "s" / "cdd" / "50ms" / "trial_0", true, true);
  const std::string table = readText(writeReport(root.string(), "Benchmark t").table_md);
  EXPECT_EQ(table.find("## Failed runs"), std::string::npos);
  EXPECT_EQ(table.find("## Runs with"), std::string::npos);
  EXPECT_EQ(table.find("failed"), std::string::npos) << table;
}

}  // namespace
}  // namespace swarmplan::bench
