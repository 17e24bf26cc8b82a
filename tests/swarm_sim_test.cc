// The swarm under communication delay: Delay Check keeps drones apart where the EGO-Swarm-like
// mode does not, zero collisions over seeded runs, and the summary agrees with its states.csv.
#include <gtest/gtest.h>

#include <fstream>

#include "cli_test_util.h"
#include "sim_scenes.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/run/overrides.h"
#include "swarmplan/run/run_summary.h"
#include "swarmplan/run/scenario_run.h"
#include "swarmplan/setup/agent_stats_json.h"
#include "test_scale.h"

namespace swarmplan {
namespace {

config::Scenario load(const std::string& rel) {
  return config::loadScenario(testing::sourcePath(rel));
}

using testing::kHeadOn;

run::RunOutcome fly(config::Scenario s, swarm::DelayMode mode, double delay_ms, std::uint64_t seed,
                    const std::string& out = "") {
  s.delay_check.check.mode = mode;
  s.network.delay_ms = delay_ms;
  s.simulation.seed = seed;
  s.simulation.compute_model = config::ComputeModel::kFixed;
  run::RunOptions o;
  o.out_dir = out;
  return run::runSimulation(s, o);
}

TEST(SwarmSim, HeadOnDelayCheckKeepsMargin) {
  const config::Scenario s = config::parseScenario(kHeadOn, "head_on.yaml");
  for (auto mode : {swarm::DelayMode::kAll, swarm::DelayMode::kCdd}) {
    const auto r = fly(s, mode, 100.0, 1);
    SCOPED_TRACE(swarm::toString(mode));
    EXPECT_TRUE(r.result.metrics.collisionFree());
    EXPECT_GE(r.result.metrics.min_inter_agent_distance_m, 2 * s.vehicle.radius_m + 0.05);
    EXPECT_TRUE(r.result.metrics.allReachedGoal());
  }
}

TEST(SwarmSim, NoDelayCheckLosesTheGuaranteeInASeededCase) {
  // 20 drones on an 8 m circle at 300 ms (RMADER's largest delay): without the delay check
  // (EGO-Swarm-like) drones act on stale plans and two of them collide (0.08 m); with it
  // (δ_DC 350 ms) none do (0.73 m). (circle10 collided here until the smoothness
  // preconditioner; its swarm now keeps J_w's margin even on stale plans.)
  config::Scenario s = load("configs/scenarios/live_circle20.yaml");
  s.simulation.time_limit_s = 20.0;  // the crossing at the centre happens within 12 s
  const auto none = fly(s, swarm::DelayMode::kNone, 300.0, 1);
  const auto cdd = fly(s, swarm::DelayMode::kCdd, 300.0, 1);
  EXPECT_FALSE(none.result.metrics.collisionFree())
      << "min distance " << none.result.metrics.min_inter_agent_distance_m;
  EXPECT_TRUE(cdd.result.metrics.collisionFree());
  EXPECT_GT(cdd.result.metrics.min_inter_agent_distance_m,
            none.result.metrics.min_inter_agent_distance_m);
}

TEST(SwarmSim, CddZeroCollisionsOnPaperForests) {
  config::Scenario s = load("configs/scenarios/paper_table1.yaml");
  const int runs = testing::scaled(20, 2);
  for (int i = 1; i <= runs; ++i) {
    s.map.generator->seed = static_cast<std::uint64_t>(i);
    s.world = config::buildWorld(s);
    const auto r = fly(s, swarm::DelayMode::kCdd, 100.0, static_cast<std::uint64_t>(i));
    SCOPED_TRACE(::testing::Message() << "map seed " << i);
    EXPECT_TRUE(r.result.metrics.collisionFree())
        << "min distance " << r.result.metrics.min_inter_agent_distance_m;
    EXPECT_TRUE(r.result.metrics.obstacleCollisionFree());
  }
}

TEST(SwarmSim, CddZeroCollisionsOnCircle10) {
  config::Scenario s = load("configs/scenarios/circle10.yaml");
  s.network.jitter_ms = 20.0;  // seeds differ through the jitter
  const int runs = testing::scaled(20, 1);
  for (int i = 1; i <= runs; ++i) {
    const auto r = fly(s, swarm::DelayMode::kCdd, 100.0, static_cast<std::uint64_t>(i));
    SCOPED_TRACE(::testing::Message() << "seed " << i);
    EXPECT_TRUE(r.result.metrics.collisionFree())
        << "min distance " << r.result.metrics.min_inter_agent_distance_m;
    EXPECT_TRUE(r.result.metrics.allReachedGoal());
  }
}

/// Every drone home and no collision, with the give-ways counted.
int expectEveryDroneHome(const run::RunOutcome& r) {
  EXPECT_TRUE(r.result.metrics.collisionFree())
      << "min distance " << r.result.metrics.min_inter_agent_distance_m;
  EXPECT_TRUE(r.result.metrics.allReachedGoal());
  int give_ways = 0;
  for (const auto& a : r.summary["agents"]) give_ways += a["give_ways"].get<int>();
  return give_ways;
}

TEST(SwarmSim, CircleCrowdUnjams) {
  // circle10 without delay: all ten drones meet at the centre at once.
  config::Scenario s = load("configs/scenarios/circle10.yaml");
  s.simulation.time_limit_s = 45.0;
  expectEveryDroneHome(fly(s, swarm::DelayMode::kCdd, 0.0, 1));
}

TEST(SwarmSim, StackedGoalCorridorSwapEveryDroneArrives) {
  // 8 drones swap ends of a 2.4 m corridor on two layers, goals stacked 1 m apart vertically
  // (issue 13: 4 of 8 never arrived). ASan's small scale flies the first 4 drones.
  config::Scenario s = load("configs/scenarios/live_corridor.yaml");
  if (testing::smallScale()) s.agents.resize(4);
  for (std::uint64_t seed : {1ULL, 2ULL}) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    expectEveryDroneHome(fly(s, swarm::DelayMode::kCdd, 50.0, seed));
    if (testing::smallScale()) break;
  }
}

TEST(SwarmSim, NarrowGapSwapEveryDroneArrives) {
  // 6 drones swap sides of a wall through one 1.2 m gap: one at a time.
  config::Scenario s = load("configs/scenarios/live_gap.yaml");
  if (testing::smallScale()) s.agents.resize(4);
  for (std::uint64_t seed : {1ULL, 2ULL}) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    expectEveryDroneHome(fly(s, swarm::DelayMode::kCdd, 50.0, seed));
    if (testing::smallScale()) break;
  }
}

TEST(SwarmSim, MazeNeedsTheGuide) {
  // The straight line to the goal leads into the maze's walls: with the guide every drone gets
  // through, without it the drones that must wind through the maze never arrive.
  config::Scenario s = load("configs/scenarios/live_maze.yaml");
  s.agents.resize(2);  // the two that cross from the west hall to the east hall
  s.simulation.time_limit_s = 60.0;
  expectEveryDroneHome(fly(s, swarm::DelayMode::kCdd, 50.0, 1));
  if (testing::smallScale()) return;
  s.planner.pipeline.remove(planner::AimRule::kGuide);
  s.simulation.time_limit_s = 15.0;
  const auto lost = fly(s, swarm::DelayMode::kCdd, 50.0, 1);
  EXPECT_TRUE(lost.result.metrics.collisionFree());
  EXPECT_FALSE(lost.result.metrics.allReachedGoal());
}

/// Every solve in J_s's metric, as before the plain solve came first.
const std::vector<planner::SolveStep> kEverySolveSmooth{
    planner::SolveStep::kSmooth, planner::SolveStep::kSlower, planner::SolveStep::kSlower};

/// A scale scene with its forest drawn from `map_seed`, flown for at most time_limit_s.
config::Scenario forest(const std::string& rel, std::uint64_t map_seed, double time_limit_s) {
  config::Scenario s = load(rel);
  run::RunOverrides o;
  o.map_seed = map_seed;
  run::applyOverrides(s, o);
  s.simulation.time_limit_s = time_limit_s;
  return s;
}

TEST(SwarmSim, KeepingTheCommittedWayEndsATopologyLivelock) {
  // scale_10, forest seed 6, seed 7: drone 0 reaches a narrow way between a cylinder and a box.
  // Topo-PRM samples its roadmap anew each replan and finds that way only some of the time; when
  // it does not, the drone is sent round the cylinder, turns back, finds the short way again, and
  // so on: without committed_way it hovers there from 17 s to the time limit. With the committed way as a
  // candidate every drone is home by 23 s. The case was found with every solve preconditioned
  // (precondition_on_retry off, as before it was added); with the default back end the same
  // flight gets home either way, so the case is flown with the old one, and once as shipped.
  config::Scenario s = forest("configs/scenarios/scale_10.yaml", 6, 35.0);
  expectEveryDroneHome(fly(s, swarm::DelayMode::kCdd, 50.0, 7));
  s.planner.pipeline.solve = kEverySolveSmooth;
  const auto kept = fly(s, swarm::DelayMode::kCdd, 50.0, 7);
  expectEveryDroneHome(kept);
  EXPECT_TRUE(kept.result.metrics.collisionFree());
  if (testing::smallScale()) return;
  s.planner.pipeline.remove(planner::CandidateSource::kCommittedWay);
  const auto lost = fly(s, swarm::DelayMode::kCdd, 50.0, 7);
  EXPECT_FALSE(lost.result.metrics.allReachedGoal());
}

TEST(SwarmSim, PlainSolveFirstEndsTheCreepBeforeNarrowWays) {
  // scale_32, forest seed 5, seed 4, cdd, 50 ms: with every solve preconditioned a drone's
  // converged plans dwell before a narrow way between two boxes (J_c pays per control point
  // inside it), each replan starts from such a plan, and the drone creeps and stalls short of
  // its goal for the rest of the flight (1 to 7 of 40 forest runs per cell at d475928). Solving
  // plainly first, in J_s's metric only when that fails, every drone is home.
  if (testing::smallScale()) GTEST_SKIP() << "32-drone flights: full scale only";
  config::Scenario s = forest("configs/scenarios/scale_32.yaml", 5, 40.0);
  expectEveryDroneHome(fly(s, swarm::DelayMode::kCdd, 50.0, 4));
  s.planner.pipeline.solve = kEverySolveSmooth;
  const auto creep = fly(s, swarm::DelayMode::kCdd, 50.0, 4);
  EXPECT_TRUE(creep.result.metrics.collisionFree());
  EXPECT_FALSE(creep.result.metrics.allReachedGoal());
}

TEST(SwarmSim, FixedComputeIsDeterministic) {
  const config::Scenario s = config::parseScenario(kHeadOn, "head_on.yaml");
  const auto a = fly(s, swarm::DelayMode::kCdd, 50.0, 3);
  const auto b = fly(s, swarm::DelayMode::kCdd, 50.0, 3);
  EXPECT_EQ(a.result.steps, b.result.steps);
  EXPECT_DOUBLE_EQ(a.result.metrics.min_inter_agent_distance_m,
                   b.result.metrics.min_inter_agent_distance_m);
  EXPECT_DOUBLE_EQ(a.result.metrics.meanTravelTime(), b.result.metrics.meanTravelTime());
}

TEST(SwarmSim, SummaryAgreesWithItsStates) {
  const config::Scenario s = config::parseScenario(kHeadOn, "head_on.yaml");
  const std::string dir = testing::tempDir("summary_states");
  const auto r = fly(s, swarm::DelayMode::kCdd, 50.0, 2, dir);
  std::ifstream in(dir + "/summary.json");
  const auto summary = nlohmann::json::parse(in);
  const auto again = run::recomputeFromStates(dir, s);
  EXPECT_EQ(summary["collision_free"], again["collision_free"]);
  EXPECT_EQ(summary["all_reached_goal"], again["all_reached_goal"]);
  // The summary samples at the integration rate, states.csv at 100 Hz: the logged minimum can
  // only be larger, and by little.
  const double online = summary["min_inter_agent_distance_m"].get<double>();
  const double logged = again["min_inter_agent_distance_m"].get<double>();
  EXPECT_LE(online, logged + 1e-4);
  EXPECT_NEAR(online, logged, 0.05);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(summary["agents"][i]["travel_time_s"].get<double>(),
                again["agents"][i]["travel_time_s"].get<double>(), 0.011);
    EXPECT_EQ(summary["agents"][i]["stops"], again["agents"][i]["stops"]);
    EXPECT_NEAR(summary["agents"][i]["path_length_m"].get<double>(),
                again["agents"][i]["path_length_m"].get<double>(), 0.05);
  }
  std::ifstream states(dir + "/states.csv");
  std::string header;
  std::getline(states, header);
  EXPECT_EQ(header, "t,agent,x,y,z,vx,vy,vz");
  EXPECT_TRUE(summary.contains("git_commit"));
  EXPECT_EQ(summary["seed"], 2);
}

TEST(SwarmSim, AgentStatsJsonHasEveryCounter) {
  swarm::AgentStats st;
  st.replans = 4;
  st.plan_failures = 1;
  st.late_plans = 2;
  st.delay_check_failures = 3;
  st.commits = 5;
  st.published = 6;
  st.replan_requests = 7;
  st.emergency_stops = 8;
  st.give_ways = 9;
  st.waiting_plans = 12;
  st.planned_peer_trajectories = 10;
  st.compute_ms = {1.0, 2.0, 3.0};
  st.last_failure = "no path";
  const nlohmann::json j = setup::toJson(st);
  EXPECT_EQ(j["replans"], 4);
  EXPECT_EQ(j["plan_failures"], 1);
  EXPECT_EQ(j["late_plans"], 2);
  EXPECT_EQ(j["delay_check_failures"], 3);
  EXPECT_EQ(j["commits"], 5);
  EXPECT_EQ(j["published"], 6);
  EXPECT_EQ(j["replan_requests"], 7);
  EXPECT_EQ(j["emergency_stops"], 8);
  EXPECT_EQ(j["give_ways"], 9);
  EXPECT_EQ(j["waiting_plans"], 12);
  EXPECT_DOUBLE_EQ(j["mean_peer_trajectories_per_plan"].get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(j["compute_ms"]["median"].get<double>(), 2.0);
  EXPECT_EQ(j["compute_ms"]["count"], 3);
  EXPECT_EQ(j["last_plan_failure"], "no path");
  st.plan_cpu_ms = 12.5;
  st.delay_check_cpu_ms = 0.25;
  st.delay_check_tests = 11;
  const nlohmann::json cpu = setup::toJson(st)["cpu_ms"];
  EXPECT_DOUBLE_EQ(cpu["planning"].get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(cpu["delay_check"].get<double>(), 0.25);
  EXPECT_EQ(cpu["delay_check_tests"], 11);
  EXPECT_DOUBLE_EQ(
      setup::toJson(swarm::AgentStats{})["mean_peer_trajectories_per_plan"].get<double>(),
      0.0);  // no plan yet

  // The simulator's summary carries each drone's counters in that form.
  const auto r =
      fly(config::parseScenario(kHeadOn, "head_on.yaml"), swarm::DelayMode::kCdd, 50.0, 2);
  ASSERT_EQ(r.summary["agents"].size(), 2u);
  double planning_ms = 0.0;
  long tests = 0;
  for (const auto& a : r.summary["agents"]) {
    for (const auto& item : j.items()) EXPECT_TRUE(a.contains(item.key())) << item.key();
    EXPECT_GT(a["replans"].get<int>(), 0);
    // Measured under fixed compute too: every plan call costs some CPU.
    EXPECT_GT(a["cpu_ms"]["planning"].get<double>(), 0.0);
    planning_ms += a["cpu_ms"]["planning"].get<double>();
    tests += a["cpu_ms"]["delay_check_tests"].get<long>();
  }
  // The run's totals are the drones' sums; head-on, each drone's `new` meets the other's.
  EXPECT_DOUBLE_EQ(r.summary["cpu_ms"]["planning"].get<double>(), planning_ms);
  EXPECT_EQ(r.summary["cpu_ms"]["delay_check_tests"].get<long>(), tests);
  EXPECT_GT(tests, 0);
}

}  // namespace
}  // namespace swarmplan
