// The bench's plots against the drone count: one set per scene family (scenes that differ only in
// size), never different scenes on one drone axis.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_test_util.h"
#include "swarmplan/bench/aggregate.h"
#include "swarmplan/bench/plots.h"

namespace swarmplan::bench {
namespace {

CellAggregate cell(const std::string& scenario, int drones, double delay_ms) {
  CellAggregate c;
  c.scenario = scenario;
  c.mode = "cdd";
  c.perception = "off";
  c.delay_ms = delay_ms;
  c.num_agents = drones;
  c.n = 3;
  c.travel_time_s = {10.0 + drones * 0.1, 9.5, 11.0 + drones * 0.1};
  c.stops = {0.1, 0.0, 0.2};
  c.delay_check_failures = {5.0, 4.0, 6.0};
  c.planning_cpu_s = {1.0, 0.9, 1.1};
  c.compute_ms_run_medians = {1.0, 1.2, 0.9};
  return c;
}

bool hasFile(const std::vector<std::string>& files, const std::string& name) {
  return std::any_of(files.begin(), files.end(), [&](const std::string& f) {
    return std::filesystem::path(f).filename() == name;
  });
}

TEST(BenchPlots, DroneCountPlotsArePerSceneFamily) {
  const std::string dir = testing::tempDir("bench_plots");
  const std::vector<CellAggregate> cells{
      cell("live_circle10", 10, 100),    cell("live_circle20", 20, 100),
      cell("live_gap", 4, 100),  // one size: no drone-count plot of its own, in none of the others
      cell("scale_32@literal", 32, 100), cell("scale_64@literal", 64, 100),
      cell("scale_32@swept", 32, 100),   cell("scale_64@swept", 64, 100)};
  const std::vector<std::string> files = writePlots(dir + "/plots", cells);
  for (const char* what : {"delay_check_failures", "stops", "travel_time", "planning_cpu"}) {
    for (const char* family : {"live_circle", "scale"}) {
      const std::string name = std::string("by_drones_") + family + "_" + what + "_100ms.png";
      EXPECT_TRUE(hasFile(files, name)) << name;
      EXPECT_GT(std::filesystem::file_size(dir + "/plots/" + name), 1000u) << name;
    }
  }
  for (const auto& f : files) {
    const std::string name = std::filesystem::path(f).filename().string();
    if (name.rfind("by_drones_", 0) != 0) continue;
    EXPECT_TRUE(name.rfind("by_drones_live_circle_", 0) == 0 ||
                name.rfind("by_drones_scale_", 0) == 0)
        << name;
  }
  EXPECT_TRUE(hasFile(files, "live_gap_travel_time.png"));
}

}  // namespace
}  // namespace swarmplan::bench
