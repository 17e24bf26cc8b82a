// Windows of periods (sim/swarm_world.h, docs/design.md 5b): with every link delayed, each drone
// runs a window of periods alone and the periods are replayed in order. The run must be the one
// of one period at a time: states.csv, trajectories.jsonl and summary.json (but its timing
// fields) identical, also when the run ends inside a window (every drone home), with sensors,
// and for 1 and 2 threads. Recording plan requests turns windows off, which gives the reference.
#include <gtest/gtest.h>

#include "summary_test_util.h"

#include <fstream>
#include <sstream>

#include "cli_test_util.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/run/scenario_run.h"
#include "test_scale.h"

namespace swarmplan {
namespace {

using testing::readAll;

struct Flown {
  std::string states, trajectories;
  nlohmann::json summary;
};

Flown fly(const config::Scenario& s, bool windows, int threads, const std::string& name) {
  const std::string dir =
      testing::tempDir(name + (windows ? "_win" : "_per") + std::to_string(threads));
  std::vector<planner::PlanRequest> requests;
  run::RunOptions o;
  o.out_dir = dir;
  o.write_picture = false;
  o.threads = threads;
  o.plan_requests = windows ? nullptr : &requests;  // recording requests: one period at a time
  (void)run::runSimulation(s, o);
  Flown f;
  f.states = readAll(dir + "/states.csv");
  f.trajectories = readAll(dir + "/trajectories.jsonl");
  f.summary = testing::withoutTiming(nlohmann::json::parse(readAll(dir + "/summary.json")));
  return f;
}

void expectSameRun(const config::Scenario& s, const std::string& name) {
  const Flown reference = fly(s, false, 1, name);
  ASSERT_FALSE(reference.states.empty());
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(::testing::Message() << "windows, " << threads << " threads");
    const Flown w = fly(s, true, threads, name);
    EXPECT_TRUE(w.states == reference.states) << "states.csv differs";
    EXPECT_TRUE(w.trajectories == reference.trajectories) << "trajectories.jsonl differs";
    EXPECT_EQ(w.summary, reference.summary);
  }
}

TEST(SimWindows, ScaleTenSameRunAsOnePeriodAtATime) {
  config::Scenario s = config::loadScenario(testing::sourcePath("configs/scenarios/scale_10.yaml"));
  s.network.delay_ms = 100.0;
  s.simulation.seed = 7;
  s.simulation.compute_model = config::ComputeModel::kFixed;
  s.simulation.time_limit_s = testing::smallScale() ? 2.0 : 6.0;
  expectSameRun(s, "win_scale10");
}

// Two drones swap in free space: the run ends when both are home, inside a window (50 ms delay:
// 24 periods a window), with jitter on the links.
TEST(SimWindows, RunEndingInsideAWindowStopsAtTheSamePeriod) {
  const config::Scenario s = config::parseScenario(R"(
name: swap
map: {bounds: {min: [-6, -3, 0], max: [6, 3, 2]}}
agents:
  - {start: [-4, 0, 1], goal: [4, 0, 1]}
  - {start: [4, 0.3, 1], goal: [-4, 0.3, 1]}
network: {delay_ms: 50, jitter_ms: 20, jitter: uniform}
simulation: {time_limit_s: 30, compute_model: fixed}
)",
                                                   "swap.yaml");
  const Flown f = fly(s, true, 2, "win_swap");
  ASSERT_TRUE(f.summary["all_reached_goal"].get<bool>());
  EXPECT_LT(f.summary["sim_time_s"].get<double>(), 30.0);
  expectSameRun(s, "win_swap");
}

TEST(SimWindows, PerceptionSameRunAsOnePeriodAtATime) {
  config::Scenario s =
      config::loadScenario(testing::sourcePath("configs/scenarios/paper_table1.yaml"));
  s.network.delay_ms = 50.0;
  s.simulation.compute_model = config::ComputeModel::kFixed;
  s.simulation.time_limit_s = testing::smallScale() ? 1.5 : 4.0;
  s.perception.enabled = true;
  expectSameRun(s, "win_perception");
}

}  // namespace
}  // namespace swarmplan
