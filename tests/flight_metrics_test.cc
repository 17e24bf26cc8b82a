#include "swarmplan/analysis/flight_metrics.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "swarmplan/analysis/states_csv.h"

namespace swarmplan::analysis {
namespace {

TEST(FlightMetrics, StraightFlightTravelTimeLengthAndNoStops) {
  MetricsAccumulator acc({Vec3(10, 0, 1)}, {0.2}, nullptr, {});
  for (int k = 0; k <= 600; ++k) {
    const double t = k * 0.01;
    const double x = std::min(2.0 * t, 10.0);
    const double v = t < 5.0 ? 2.0 : 0.0;
    acc.add(t, {Vec3(x, 0, 1)}, {Vec3(v, 0, 0)});
  }
  const SwarmMetrics m = acc.result();
  ASSERT_EQ(m.agents.size(), 1u);
  EXPECT_TRUE(m.agents[0].reached_goal);
  EXPECT_NEAR(m.agents[0].travel_time_s, 4.85, 0.011);  // within 0.3 m of the goal
  EXPECT_NEAR(m.agents[0].path_length_m, 10.0, 1e-9);
  EXPECT_EQ(m.agents[0].stops, 0);  // the final stop does not count
  EXPECT_TRUE(m.allReachedGoal());
}

TEST(FlightMetrics, CountsIntermediateStops) {
  MetricsAccumulator acc({Vec3(100, 0, 1)}, {0.2}, nullptr, {});
  double x = 0;
  for (int k = 0; k <= 3000; ++k) {
    const double t = k * 0.01;
    // Moves, halts for 1 s at t in [5, 6) and [15, 16), moves again.
    const bool halted = (t >= 5 && t < 6) || (t >= 15 && t < 16);
    const double v = halted ? 0.0 : 1.0;
    x += v * 0.01;
    acc.add(t, {Vec3(x, 0, 1)}, {Vec3(v, 0, 0)});
  }
  EXPECT_EQ(acc.result().agents[0].stops, 2);
  EXPECT_FALSE(acc.result().agents[0].reached_goal);
}

TEST(FlightMetrics, CollisionAndMinimumDistance) {
  MetricsAccumulator acc({Vec3(5, 0, 1), Vec3(-5, 0, 1)}, {0.2, 0.2}, nullptr, {});
  for (int k = 0; k <= 100; ++k) {
    const double t = k * 0.01;
    acc.add(t, {Vec3(-1 + t, 0.35, 1), Vec3(1 - t, 0, 1)}, {Vec3(1, 0, 0), Vec3(-1, 0, 0)});
  }
  const SwarmMetrics m = acc.result();
  EXPECT_NEAR(m.min_inter_agent_distance_m, 0.35, 1e-9);
  EXPECT_EQ(m.collision_pairs, 1);
  EXPECT_FALSE(m.collisionFree());
  EXPECT_NEAR(m.first_collision_time_s, 0.9, 0.011);
}

TEST(FlightMetrics, ObstacleCollisionUsesBodyRadius) {
  const std::vector<map::Obstacle> obstacles = {map::Box{Vec3(1, -1, 0), Vec3(2, 1, 2)}};
  MetricsAccumulator acc({Vec3(5, 0, 1)}, {0.2}, &obstacles, {});
  acc.add(0.0, {Vec3(0.75, 0, 1)}, {Vec3::Zero()});
  EXPECT_FALSE(acc.result().agents[0].obstacle_collision);
  EXPECT_NEAR(acc.result().agents[0].min_obstacle_clearance_m, 0.25, 1e-9);
  acc.add(0.1, {Vec3(0.5, 0, 1)}, {Vec3::Zero()});
  EXPECT_FALSE(acc.result().agents[0].obstacle_collision);
  acc.add(0.2, {Vec3(0.9, 0, 1)}, {Vec3::Zero()});
  EXPECT_TRUE(acc.result().agents[0].obstacle_collision);
}

TEST(StatesCsv, RoundTripAndRejectsMalformed) {
  const std::string path = ::testing::TempDir() + "states_rt.csv";
  {
    std::ofstream out(path);
    writeStatesHeader(out);
    for (int k = 0; k < 5; ++k) {
      writeStates(
          out, StateSample{
                   k * 0.01, {Vec3(k, 1, 2), Vec3(-k, 0.5, 1)}, {Vec3(1, 0, 0), Vec3(-1, 0, 0)}});
    }
  }
  const auto s = readStatesCsv(path);
  ASSERT_EQ(s.size(), 5u);
  ASSERT_EQ(s[4].positions.size(), 2u);
  EXPECT_NEAR(s[4].positions[1].x(), -4.0, 1e-9);
  EXPECT_NEAR(s[3].t_s, 0.03, 1e-9);
  {
    std::ofstream out(path);
    out << "t,agent,x,y,z,vx,vy,vz\n0,0,1,2,3,0,0,0\n0,0,1,2,oops,0,0,0\n";
  }
  EXPECT_THROW(readStatesCsv(path), std::runtime_error);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace swarmplan::analysis
