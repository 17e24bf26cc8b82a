// Parallel simulation: the thread pool, the Agent's step in halves, and seeded multi-drone
// fixed-compute runs that are identical (states.csv, trajectories.jsonl, summary.json but for its
// timing fields, recorded plan requests) for 1, 2 and 3 threads, with and without zero-delay
// links. Speed is measured in the README's figures, never asserted here.
#include <gtest/gtest.h>

#include "summary_test_util.h"

#include <atomic>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "cli_test_util.h"
#include "straight_planner.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/run/scenario_run.h"
#include "swarmplan/sim/thread_pool.h"
#include "swarmplan/swarm/agent.h"
#include "test_scale.h"

namespace swarmplan {
namespace {

using testing::readAll;

TEST(ThreadPool, RunsEveryIndexOnceOverManyBatches) {
  for (const int threads : {1, 2, 3, 5}) {
    sim::ThreadPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (std::size_t count : {0u, 1u, 2u, 7u, 100u}) {
      for (int batch = 0; batch < 50; ++batch) {
        std::vector<std::atomic<int>> hits(count);
        pool.parallelFor(count, [&](std::size_t i) { hits[i].fetch_add(1); });
        for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(hits[i].load(), 1) << i;
      }
    }
  }
  EXPECT_THROW(sim::ThreadPool(0), UsageError);
}

TEST(ThreadPool, RethrowsTheLowestIndexAfterRunningEveryCall) {
  sim::ThreadPool pool(3);
  std::vector<std::atomic<int>> hits(40);
  try {
    pool.parallelFor(hits.size(), [&](std::size_t i) {
      hits[i].fetch_add(1);
      if (i == 31 || i == 17 || i == 23) throw std::runtime_error(std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "17");
  }
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  // The pool is still usable.
  std::atomic<int> sum{0};
  pool.parallelFor(10, [&](std::size_t i) { sum += static_cast<int>(i); });
  EXPECT_EQ(sum.load(), 45);
}

TEST(ThreadPool, ThreadCpuClockAdvancesWithWork) {
  const double t0 = sim::threadCpuSeconds();
  volatile double x = 0.0;
  for (int i = 0; i < 5'000'000; ++i) x = x + 1e-9 * i;
  EXPECT_GT(sim::threadCpuSeconds(), t0);
}

// beginStep + runPlan + finishPlan is step(), message for message and counter for counter.
TEST(AgentHalves, SplitStepEqualsStep) {
  swarm::AgentOptions o;
  o.goal = Vec3(10, 0, 1);
  o.delay_check.mode = swarm::DelayMode::kCdd;
  o.delay_check.window_s = 0.15;
  const auto fixed = [](const planner::PlanResult&) { return 0.01; };
  testing::StraightPlanner pa, pb;
  swarm::Agent a(o, Vec3(0, 0, 1), 0.0, &pa, fixed);
  swarm::Agent b(o, Vec3(0, 0, 1), 0.0, &pb, fixed);
  int plans = 0;
  for (int k = 0; k <= 300; ++k) {
    const double t = k * 0.01;
    const auto out_a = a.step(t, {});
    swarm::Agent::StepStart s = b.beginStep(t, {});
    if (s.plan) {
      ++plans;
      EXPECT_THROW(b.beginStep(t + 0.01, {}), UsageError);  // the plan must be finished first
      EXPECT_THROW(b.requestReplan(t), UsageError);
      b.finishPlan(b.runPlan(*s.plan));
    }
    ASSERT_EQ(out_a.size(), s.publish.size()) << t;
    for (std::size_t i = 0; i < out_a.size(); ++i) {
      EXPECT_EQ(traj::toJsonString(out_a[i]), traj::toJsonString(s.publish[i]));
    }
    ASSERT_EQ(a.phase(), b.phase()) << t;
  }
  EXPECT_GT(plans, 2);
  EXPECT_EQ(a.stats().replans, b.stats().replans);
  EXPECT_EQ(a.stats().commits, b.stats().commits);
  EXPECT_EQ(a.committed().controlPoints(), b.committed().controlPoints());
  EXPECT_THROW(b.finishPlan({}), UsageError);  // nothing started
}

struct Flown {
  std::string states, trajectories;
  nlohmann::json summary;
  std::vector<planner::PlanRequest> requests;
};

using testing::withoutTiming;  // what may differ between thread counts: the timing fields

Flown fly(const config::Scenario& s, int threads, const std::string& name) {
  const std::string dir = testing::tempDir(name + "_t" + std::to_string(threads));
  Flown f;
  run::RunOptions o;
  o.out_dir = dir;
  o.write_picture = false;
  o.threads = threads;
  o.plan_requests = &f.requests;
  const run::RunOutcome r = run::runSimulation(s, o);
  EXPECT_EQ(r.summary["threads"].get<int>(), threads);
  f.states = readAll(dir + "/states.csv");
  f.trajectories = readAll(dir + "/trajectories.jsonl");
  f.summary = nlohmann::json::parse(readAll(dir + "/summary.json"));
  return f;
}

void expectSameFlight(const Flown& a, const Flown& b, int threads) {
  SCOPED_TRACE(::testing::Message() << threads << " threads against 1");
  ASSERT_FALSE(a.states.empty());
  EXPECT_TRUE(a.states == b.states) << "states.csv differs";
  EXPECT_TRUE(a.trajectories == b.trajectories) << "trajectories.jsonl differs";
  EXPECT_EQ(withoutTiming(a.summary), withoutTiming(b.summary));
  ASSERT_EQ(a.requests.size(), b.requests.size());
  for (std::size_t i = 0; i < a.requests.size(); ++i) {
    EXPECT_EQ(a.requests[i].seed, b.requests[i].seed) << i;
    EXPECT_EQ(a.requests[i].start_time_s, b.requests[i].start_time_s) << i;
    EXPECT_EQ(a.requests[i].start.pos_m, b.requests[i].start.pos_m) << i;
    EXPECT_EQ(a.requests[i].peers.size(), b.requests[i].peers.size()) << i;
  }
}

config::Scenario scale10(double delay_ms, swarm::DelayMode mode) {
  config::Scenario s = config::loadScenario(testing::sourcePath("configs/scenarios/scale_10.yaml"));
  s.network.delay_ms = delay_ms;
  s.delay_check.check.mode = mode;
  s.simulation.seed = 7;
  s.simulation.compute_model = config::ComputeModel::kFixed;
  s.simulation.time_limit_s = testing::smallScale() ? 2.0 : 6.0;
  return s;
}

// Every link delayed (100 ms): the drones step, plan and fly in parallel.
TEST(ParallelSim, DelayedLinksSameRunForAnyThreadCount) {
  const config::Scenario s = scale10(100.0, swarm::DelayMode::kCdd);
  const Flown one = fly(s, 1, "par_delayed");
  EXPECT_GT(one.requests.size(), 20u);
  for (const int threads : {2, 3}) expectSameFlight(one, fly(s, threads, "par_delayed"), threads);
}

// Zero-delay links: receiving and publishing stay in drone order (drone j hears drone i < j in
// the same period), the plans run in parallel.
TEST(ParallelSim, ZeroDelayLinksSameRunForAnyThreadCount) {
  const config::Scenario s = scale10(0.0, swarm::DelayMode::kNone);
  const Flown one = fly(s, 1, "par_zero");
  EXPECT_GT(one.requests.size(), 20u);
  for (const int threads : {2, 3}) expectSameFlight(one, fly(s, threads, "par_zero"), threads);
}

// With perception every drone senses on its own map, in parallel.
TEST(ParallelSim, PerceptionSameRunForAnyThreadCount) {
  config::Scenario s =
      config::loadScenario(testing::sourcePath("configs/scenarios/paper_table1.yaml"));
  s.network.delay_ms = 50.0;
  s.simulation.compute_model = config::ComputeModel::kFixed;
  s.simulation.time_limit_s = testing::smallScale() ? 1.5 : 4.0;
  s.perception.enabled = true;
  const Flown one = fly(s, 1, "par_perception");
  expectSameFlight(one, fly(s, 2, "par_perception"), 2);
}

}  // namespace
}  // namespace swarmplan
