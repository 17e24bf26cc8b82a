// The single-drone planner on seeded forests of the paper's density (issue: planned trajectories
// are collision-free with clearance >= the drone radius, within v_max and a_max (+5%), and reach
// the goal).
#include <gtest/gtest.h>

#include <cmath>

#include "cli_test_util.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/planner/planner.h"
#include "swarmplan/run/single_flight.h"
#include "swarmplan/setup/drone_options.h"
#include "swarmplan/setup/world_maps.h"
#include "test_scale.h"

namespace swarmplan {
namespace {

config::Scenario paperWithSeed(std::uint64_t map_seed) {
  config::Scenario s =
      config::loadScenario(testing::sourcePath("configs/scenarios/paper_table1.yaml"));
  s.map.generator->seed = map_seed;
  s.world = config::buildWorld(s);
  config::validateScenario(s);
  return s;
}

TEST(PlannerForest, SeededForestsSafeFeasibleAndReachGoal) {
  const int forests = testing::scaled(50, 4);
  int reached = 0;
  for (int seed = 1; seed <= forests; ++seed) {
    const config::Scenario s = paperWithSeed(static_cast<std::uint64_t>(seed));
    const int agent = seed % 3;
    const run::SingleFlight f = run::flySingle(s, agent);
    SCOPED_TRACE(::testing::Message() << "map seed " << seed << " agent " << agent);
    EXPECT_GE(f.min_clearance_m, s.vehicle.radius_m);
    EXPECT_LE(f.max_speed_mps, 1.05 * s.vehicle.v_max_mps);
    EXPECT_LE(f.max_acceleration_mps2, 1.05 * s.vehicle.a_max_mps2);
    EXPECT_TRUE(f.reached_goal) << "travel " << f.travel_time_s << " s";
    reached += f.reached_goal ? 1 : 0;
  }
  EXPECT_EQ(reached, forests);
}

TEST(PlannerForest, PlanResultCarriesCandidatesAndEndsAtRest) {
  const config::Scenario s = paperWithSeed(3);
  const setup::WorldMaps maps = setup::buildMaps(s);
  planner::Planner planner(setup::plannerOptions(s), maps.inflated.get(), maps.esdf.get());
  planner.setCheckField(maps.exact.get());
  planner::PlanRequest req;
  req.start.pos_m = s.agents[0].start;
  req.start_time_s = 2.0;
  req.local_goal = s.agents[0].start + Vec3(7.0, 0.0, 0.0);
  const planner::PlanResult r = planner.plan(req);
  ASSERT_TRUE(r.ok()) << r.reason;
  ASSERT_GE(r.chosen, 0);
  EXPECT_GE(r.candidates.size(), 1u);
  EXPECT_DOUBLE_EQ(r.trajectory.startTime(), 2.0);
  EXPECT_NEAR(r.trajectory.knotSpan(), setup::plannerOptions(s).knot_span_s, 1e-12);
  const double te = r.trajectory.endTime();
  EXPECT_LT(r.trajectory.velocity(te).norm(), 1e-9);
  EXPECT_LT(r.trajectory.acceleration(te).norm(), 1e-9);
  EXPECT_LT((r.trajectory.position(2.0) - req.start.pos_m).norm(), 1e-9);
  for (const auto& c : r.candidates) {
    if (c.feasible())
      EXPECT_LE(r.candidates[static_cast<std::size_t>(r.chosen)].cost, c.cost + 1e-9);
  }
}

TEST(PlannerForest, LazyFrontEndPlansWhatTheFullOneDoes) {
  // Local goals in sight and out of sight around each drone of a paper forest: the lazy front
  // end (straight way first, Topo-PRM only when it is not enough) returns the same trajectory as
  // the full one, and skips the roadmap where the straight way is in sight and feasible.
  const config::Scenario s = paperWithSeed(5);
  const setup::WorldMaps maps = setup::buildMaps(s);
  planner::PlannerOptions lazy_o = setup::plannerOptions(s);
  planner::PlannerOptions full_o = lazy_o;
  full_o.pipeline.remove(planner::CandidateSource::kStraight);
  planner::Planner lazy(lazy_o, maps.inflated.get(), maps.esdf.get());
  planner::Planner full(full_o, maps.inflated.get(), maps.esdf.get());
  lazy.setCheckField(maps.exact.get());
  full.setCheckField(maps.exact.get());
  int skipped = 0, searched = 0;
  for (const auto& agent : s.agents) {
    for (int k = 0; k < 8; ++k) {
      planner::PlanRequest req;
      req.start.pos_m = agent.start;
      req.start_time_s = 1.0;
      const double th = 2.0 * M_PI * k / 8.0;
      req.local_goal = agent.start + 7.0 * Vec3(std::cos(th), std::sin(th), 0.0);
      req.seed = static_cast<std::uint64_t>(k + 1);
      const planner::PlanResult a = lazy.plan(req);
      const planner::PlanResult b = full.plan(req);
      SCOPED_TRACE(::testing::Message() << "agent start " << agent.start.transpose() << " k " << k);
      ASSERT_EQ(a.status, b.status) << a.reason << " / " << b.reason;
      if (!a.ok()) continue;
      EXPECT_EQ(a.trajectory.controlPoints(), b.trajectory.controlPoints());
      if (a.topo_paths == 0 && a.candidates.size() == 1) {
        ++skipped;
      } else {
        ++searched;
      }
    }
  }
  EXPECT_GT(skipped, 0);
  EXPECT_GT(searched, 0);
}

TEST(PlannerForest, FailuresAreStatusesNotExceptions) {
  const config::Scenario s = paperWithSeed(3);
  const setup::WorldMaps maps = setup::buildMaps(s);
  planner::Planner planner(setup::plannerOptions(s), maps.inflated.get(), maps.esdf.get());
  planner.setCheckField(maps.exact.get());
  planner::PlanRequest nan_req;
  nan_req.start.pos_m = Vec3(std::nan(""), 0, 1);
  EXPECT_EQ(planner.plan(nan_req).status, planner::PlanStatus::kInvalidRequest);
  // Start inside an obstacle.
  const auto& box = std::get<map::Box>(s.world.obstacles.front());
  planner::PlanRequest in_obstacle;
  in_obstacle.start.pos_m = 0.5 * (box.min + box.max);
  in_obstacle.local_goal = s.agents[0].goal;
  const planner::PlanResult r = planner.plan(in_obstacle);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.reason.empty());
  // Start equal to the goal: a trajectory at rest.
  planner::PlanRequest same;
  same.start.pos_m = s.agents[0].start;
  same.local_goal = s.agents[0].start;
  const planner::PlanResult rs = planner.plan(same);
  if (rs.ok()) {
    EXPECT_LT((rs.trajectory.position(rs.trajectory.endTime()) - same.start.pos_m).norm(), 0.3);
  }
}

}  // namespace
}  // namespace swarmplan
