// Drones fly forests they have never seen: with perception on every drone plans on the map its
// own camera built, and the flights stay free of drone-drone and obstacle collisions (measured
// against the true obstacles). Plus the summary's perception block and the CLI override.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_test_util.h"
#include "sim_scenes.h"
#include "early_back_end.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/run/scenario_run.h"
#include "test_scale.h"

namespace swarmplan {
namespace {

run::RunOutcome flyPerceiving(config::Scenario s, std::uint64_t map_seed, double delay_ms,
                              const std::string& out = "") {
  s.perception.enabled = true;
  s.delay_check.check.mode = swarm::DelayMode::kCdd;
  s.network.delay_ms = delay_ms;
  s.simulation.seed = map_seed;
  s.simulation.compute_model = config::ComputeModel::kFixed;
  if (s.map.generator) {
    s.map.generator->seed = map_seed;
    s.world = config::buildWorld(s);
  }
  run::RunOptions o;
  o.out_dir = out;
  return run::runSimulation(s, o);
}

TEST(PerceptionSwarm, UnseenPaperForestsCollisionFree) {
  const config::Scenario s =
      config::loadScenario(testing::sourcePath("configs/scenarios/paper_table1.yaml"));
  const int runs = testing::scaled(3, 1);
  for (int i = 1; i <= runs; ++i) {
    const auto r = flyPerceiving(s, static_cast<std::uint64_t>(i), 50.0);
    SCOPED_TRACE(::testing::Message() << "map seed " << i);
    EXPECT_TRUE(r.result.metrics.collisionFree())
        << "min distance " << r.result.metrics.min_inter_agent_distance_m;
    EXPECT_TRUE(r.result.metrics.obstacleCollisionFree());
    EXPECT_TRUE(r.result.metrics.allReachedGoal());
    const auto& p = r.summary["perception"];
    ASSERT_TRUE(p["enabled"].get<bool>());
    for (const auto& a : p["agents"]) {
      // The drone mapped part of the forest (about a corridor along its flight), not all of it.
      EXPECT_GT(a["known_fraction"].get<double>(), 0.02);
      EXPECT_LT(a["known_fraction"].get<double>(), 0.9);
      EXPECT_GT(a["occupied_voxels"].get<long>(), 50);
      // Voxels whose centre is inside an obstacle but that the drone believes free exist only in
      // the surface layer (a ray passed through their free corner): no hole a voxel deep.
      EXPECT_LT(a["false_free_max_depth_m"].get<double>(), s.map.resolution_m);
    }
  }
}

using testing::kPillars;

// A wall across the whole corridor that a short-sighted camera sees only ~1.5 m ahead, with the
// drone at full speed: no replan can go around it or stop in time, so the drone must brake in
// front of it. (Seen 2 m ahead, a replan that stops before it passes the CHECK since the limits
// polish, and no brake is needed.)
const char* kLateWall = R"(
name: late_wall
map:
  bounds: {min: [-2, -2, 0], max: [12, 2, 2]}
  obstacles:
    - {type: box, min: [5, -2, 0], max: [5.4, 2, 2]}
agents:
  - {start: [0, 0, 1], goal: [10, 0, 1]}
perception: {enabled: on, camera: {range_m: RANGE}}
simulation: {time_limit_s: 10}
)";

TEST(PerceptionSwarm, BrakesInFrontOfAWallSeenLate) {
  for (const char* range : {"1.0", "1.5"}) {
    std::string text = kLateWall;
    text.replace(text.find("RANGE"), 5, range);
    const config::Scenario s = config::parseScenario(text, "late_wall.yaml");
    const auto r = flyPerceiving(s, 1, 50.0);
    SCOPED_TRACE(::testing::Message() << "camera range " << range << " m");
    const auto& a = r.summary["agents"][0];
    EXPECT_GE(a["emergency_stops"].get<int>(), 1);
    EXPECT_TRUE(r.result.metrics.obstacleCollisionFree());
    EXPECT_GT(a["min_obstacle_clearance_m"].get<double>(), s.vehicle.radius_m + 0.05);
    EXPECT_FALSE(r.result.metrics.allReachedGoal());  // the wall closes the corridor
    // It was at speed when it saw the wall; with 1.0 m of sight the stop in observed space (the
    // known window, 0.67 s, at r + margin = 0.25 m from unobserved space) holds it below about
    // (1.0 - 0.25) / 0.67 = 1.12 m/s (the sight is along the ray, the window along the path; it
    // flew 1.28 m/s, against 1.74 m/s with 1.5 m of sight).
    if (std::string(range) == "1.5") {
      EXPECT_GT(a["max_speed_mps"].get<double>(), 1.5);
    } else {
      EXPECT_LT(a["max_speed_mps"].get<double>(), 1.45);
      EXPECT_GT(a["max_speed_mps"].get<double>(), 0.8);
    }
  }
}

// A leader that brakes at the late wall with a follower behind it: the follower's plans were
// checked against the leader's trajectory before the brake, so without peer_brake it runs into
// the stopped leader in some of these cases (it did in 3 of 9 at this commit). With it, every
// one is collision-free: the brake fails the follower's pending check and the follower brakes
// once no replan can take over in time (swarm/agent.h). If the peer_brake=off side stops
// colliding, the scene no longer attacks the mechanism: make it harder.
TEST(PerceptionSwarm, AFollowerDoesNotRunIntoALeaderBrakingAtALateWall) {
  const std::string base = R"(
name: late_wall_follow
map:
  bounds: {min: [-4, -2, 0], max: [12, 2, 2]}
  obstacles:
    - {type: box, min: [5, -2, 0], max: [5.4, 2, 2]}
agents:
  - {start: [0, 0, 1], goal: [10, 0, 1]}
  - {start: [BEHIND, 0, 1], goal: [10, 0.6, 1]}
perception: {enabled: on, camera: {range_m: 1.5}}
simulation: {time_limit_s: 10}
)";
  // Every build flies all nine configurations (the sanitizer build's single one, 80 ms at
  // -1.2 m, stopped colliding without the peer brake with the conservative perception CHECK).
  const std::vector<double> delays{50, 80, 100};
  const std::vector<std::string> behind{"-1.0", "-1.2", "-1.5"};
  int unprotected_collisions = 0;
  for (const double delay : delays) {
    for (const auto& b : behind) {
      std::string text = base;
      text.replace(text.find("BEHIND"), 6, b);
      config::Scenario s = config::parseScenario(text, "late_wall_follow.yaml");
      // Rest-point yielding keeps the follower's plans from stopping where the leader's
      // brake stops, which alone avoids these collisions; off, the brake is what protects.
      // Without the preconditioner (off by default with perception): the leader, braked
      // against the full wall, then moves along it at its map clearance and grazes it in 2 of
      // 18 cases (0.158-0.195 m true clearance): the voxel map's overestimate exceeds the
      // CHECK's allowance (docs/design.md, section 8). Without the committed way: at 50 ms with
      // the follower at -1.2 m the leader plans through the part of the wall it has not seen
      // (unknown space is free) and touches it (0.029 m). With the default pipeline all 18
      // configurations are collision-free (checked when the committed way landed).
      testing::useEarlyBackEnd(s);
      // The occluded-layer prior (added later) changes these flights too.
      s.perception.fusion.occluded_layer = false;
      for (const bool peer_brake : {true, false}) {
        s.agent.peer_brake = peer_brake;
        const auto r = flyPerceiving(s, 1, delay);
        const double d = r.result.metrics.min_inter_agent_distance_m;
        SCOPED_TRACE(::testing::Message() << "delay " << delay << " ms, follower at x = " << b
                                          << ", peer_brake " << peer_brake << ", min " << d);
        EXPECT_TRUE(r.result.metrics.obstacleCollisionFree());
        if (peer_brake) {
          EXPECT_TRUE(r.result.metrics.collisionFree());
          EXPECT_GT(d, 2 * s.vehicle.radius_m + 0.05);
        } else if (!r.result.metrics.collisionFree()) {
          ++unprotected_collisions;
        }
      }
    }
  }
  EXPECT_GE(unprotected_collisions, 1);
}

TEST(PerceptionSwarm, SummaryReportsFramesAndPerceptionOff) {
  const config::Scenario s = config::parseScenario(kPillars, "pillars.yaml");
  const std::string dir = testing::tempDir("perception_summary");
  const auto on = flyPerceiving(s, 3, 50.0, dir);
  EXPECT_TRUE(on.result.metrics.collisionFree());
  EXPECT_TRUE(on.result.metrics.obstacleCollisionFree());
  EXPECT_TRUE(on.result.metrics.allReachedGoal());
  std::ifstream in(dir + "/summary.json");
  const auto j = nlohmann::json::parse(in);
  const auto& p = j["perception"];
  EXPECT_TRUE(p["enabled"].get<bool>());
  EXPECT_DOUBLE_EQ(p["camera"]["range_m"].get<double>(), 4.0);
  // 4 scan frames per drone, then 15 Hz over the simulated time.
  const double expected = 2 * (4 + 15 * j["sim_time_s"].get<double>());
  EXPECT_NEAR(p["frames"].get<double>(), expected, 2 * 1.0);
  EXPECT_EQ(p["frame_ms"]["count"].get<double>(), p["frames"].get<double>());
  EXPECT_GT(p["frame_ms"]["median"].get<double>(), 0.0);
  EXPECT_GE(p["frame_ms"]["p99"].get<double>(), p["frame_ms"]["median"].get<double>());
  ASSERT_EQ(p["agents"].size(), 2u);

  config::Scenario off = s;
  off.perception.enabled = false;
  run::RunOptions o;
  const auto r = run::runSimulation(off, o);
  EXPECT_FALSE(r.summary["perception"]["enabled"].get<bool>());
  EXPECT_FALSE(r.summary["perception"].contains("frames"));
}

}  // namespace
}  // namespace swarmplan
