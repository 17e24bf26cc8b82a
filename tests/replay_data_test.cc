// viz::loadReplayData (swarmplan view / export) on a hand-made run directory, and the page's
// escaping.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_test_util.h"
#include "swarmplan/analysis/states_csv.h"
#include "swarmplan/common/check.h"
#include "swarmplan/map/map_json.h"
#include "swarmplan/traj/trajectory_msg.h"
#include "swarmplan/viz/replay_data.h"
#include "swarmplan/viz/replay_page.h"

namespace swarmplan {
namespace {

using testing::tempDir;

/// Two drones of radius 0.25 flying at each other along y = 0 at 1 m/s each: drone 0 from
/// x = -2, drone 1 from x = 2 (at y = 2 until t = 1 s, then on the line). They are closer than
/// 0.5 m from t = 1.76 s to 2.25 s and meet at t = 2 s. Two boxes lie 1 m beside the line.
std::string writeRun(const std::string& name) {
  const std::string dir = tempDir(name);
  map::WorldMap world;
  world.bounds = {Vec3(-5, -5, 0), Vec3(5, 5, 2)};
  world.obstacles.push_back(map::Box{Vec3(-1.2, -3, 0), Vec3(-1.0, -1, 2)});
  world.obstacles.push_back(map::Box{Vec3(-1.2, 1, 0), Vec3(-1.0, 3, 2)});
  std::ofstream(dir + "/map.json") << map::toJson(world).dump();
  {
    std::ofstream states(dir + "/states.csv");
    analysis::writeStatesHeader(states);
    for (int k = 0; k <= 300; ++k) {
      analysis::StateSample s;
      s.t_s = k * 0.01;
      s.positions = {Vec3(-2 + s.t_s, 0, 1), Vec3(2 - s.t_s, 2, 1)};
      s.velocities = {Vec3(1, 0, 0), Vec3(-1, 0, 0)};
      if (s.t_s >= 1.0) s.positions[1].y() = 0.0;  // drone 1 steps onto drone 0's line
      analysis::writeStates(states, s);
    }
  }
  {
    std::ofstream trajs(dir + "/trajectories.jsonl");
    const traj::UniformBspline a(
        std::vector<Vec3>{Vec3(-2, 0, 1), Vec3(-1, 0, 1), Vec3(0, 0, 1), Vec3(1, 0, 1)}, 0.0, 1.0);
    trajs << traj::toJsonString(traj::TrajectoryMsg::fromBspline(
                 a, 0, 1, traj::TrajectoryMsg::Kind::kCommitted, 0.25, 0.25))
          << '\n';
    trajs << traj::toJsonString(traj::TrajectoryMsg::fromBspline(
                 a, 0, 2, traj::TrajectoryMsg::Kind::kNew, 0.1, 0.25))
          << '\n';
    trajs << traj::toJsonString(traj::TrajectoryMsg::fromBspline(
                 a, 1, 1, traj::TrajectoryMsg::Kind::kCommitted, 0.0, 0.25))
          << "\n\n";
  }
  nlohmann::json summary;
  summary["scenario"] = "hand</script>made";
  summary["mode"] = "cdd";
  summary["agents"] = {{{"id", 0}, {"replans", 3}, {"events", {{{"t", 2.5}, {"kind", "give_way"}}}}},
                       {{"id", 1}, {"replans", 4}}};
  std::ofstream(dir + "/summary.json") << summary.dump();
  return dir;
}

TEST(ReplayData, ReadsARunDirectory) {
  const std::string dir = writeRun("replay_ok");
  viz::ReplayOptions o;
  o.state_step_s = 0.1;
  const nlohmann::json d = viz::loadReplayData(dir, o);
  EXPECT_EQ(d["run"]["num_agents"], 2);
  EXPECT_DOUBLE_EQ(d["run"]["t_end"].get<double>(), 3.0);
  EXPECT_EQ(d["obstacles"].size(), 2u);
  ASSERT_EQ(d["times"].size(), 31u);  // every 0.1 s of 0..3 s
  EXPECT_EQ(d["states"][0].size(), 12u);
  EXPECT_DOUBLE_EQ(d["states"][10][0].get<double>(), -1.0);  // drone 0's x at t = 1 s
  EXPECT_DOUBLE_EQ(d["agents"][0]["radius"].get<double>(), 0.25);
  EXPECT_EQ(d["agents"][1]["summary"]["replans"], 4);
  EXPECT_FALSE(d["agents"][0]["summary"].contains("events"));

  // Drone 0's messages ordered by stamp; sampled from the stamp (0.1 s) to the end (1 s).
  const auto& msgs = d["trajectories"][0];
  ASSERT_EQ(msgs.size(), 2u);
  EXPECT_EQ(msgs[0]["kind"], "new");
  EXPECT_EQ(msgs[1]["kind"], "committed");
  const traj::UniformBspline a(
      std::vector<Vec3>{Vec3(-2, 0, 1), Vec3(-1, 0, 1), Vec3(0, 0, 1), Vec3(1, 0, 1)}, 0.0, 1.0);
  const auto& pts = msgs[0]["points"];
  ASSERT_EQ(pts.size(), 3u * 10u);  // 0.1, 0.2, ..., 1.0
  EXPECT_NEAR(pts[0].get<double>(), a.position(0.1).x(), 1e-3);
  EXPECT_NEAR(pts[pts.size() - 3].get<double>(), a.position(1.0).x(), 1e-3);
  EXPECT_DOUBLE_EQ(msgs[0]["t0"].get<double>(), 0.1);

  // Events in time order: one collision (from the first instant closer than 0.5 m), the
  // closest approach where they meet, the give-way summary.json stamped; no obstacle contact.
  std::map<std::string, std::vector<double>> at;
  double last = -1.0;
  for (const auto& e : d["events"]) {
    EXPECT_GE(e["t"].get<double>(), last);
    last = e["t"].get<double>();
    at[e["kind"].get<std::string>()].push_back(last);
  }
  ASSERT_EQ(at["collision"].size(), 1u);
  EXPECT_NEAR(at["collision"][0], 1.76, 1e-9);
  ASSERT_EQ(at["closest_approach"].size(), 1u);
  EXPECT_NEAR(at["closest_approach"][0], 2.0, 1e-9);
  ASSERT_EQ(at["give_way"].size(), 1u);
  EXPECT_DOUBLE_EQ(at["give_way"][0], 2.5);
  EXPECT_TRUE(at["obstacle_collision"].empty());
}

TEST(ReplayData, ObstacleContactIsAnEvent) {
  const std::string dir = writeRun("replay_obstacle");
  {
    std::ofstream states(dir + "/states.csv");
    analysis::writeStatesHeader(states);
    for (int k = 0; k <= 100; ++k) {
      analysis::StateSample s;
      s.t_s = k * 0.01;
      s.positions = {Vec3(-3, 0, 1), Vec3(-1.1, -2 + 3 * s.t_s, 1)};  // drone 1 along x = -1.1
      s.velocities = {Vec3::Zero(), Vec3(0, 3, 0)};
      analysis::writeStates(states, s);
    }
  }
  const nlohmann::json d = viz::loadReplayData(dir);
  int hits = 0;
  for (const auto& e : d["events"]) {
    if (e["kind"] == "obstacle_collision") {
      ++hits;
      EXPECT_EQ(e["agents"][0], 1);
    }
  }
  // It starts inside the first box (y in [-3, -1]), clears it past y = -0.75 and touches the
  // second from y = 0.75 on: two contacts.
  EXPECT_EQ(hits, 2);
}

TEST(ReplayData, BadInputNamesTheFile) {
  auto message = [](const std::string& dir) {
    try {
      (void)viz::loadReplayData(dir);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("/nonexistent/run").find("/nonexistent/run"), std::string::npos);
  std::string dir = writeRun("replay_missing");
  std::filesystem::remove(dir + "/trajectories.jsonl");
  EXPECT_NE(message(dir).find("trajectories.jsonl: missing"), std::string::npos);
  dir = writeRun("replay_bad_summary");
  std::ofstream(dir + "/summary.json") << "{\"agents\": ";
  EXPECT_NE(message(dir).find("summary.json: malformed JSON"), std::string::npos);
  dir = writeRun("replay_bad_msg");
  std::ofstream(dir + "/trajectories.jsonl", std::ios::app) << "{\"agent\": 7}\n";
  EXPECT_NE(message(dir).find("trajectories.jsonl:5:"), std::string::npos) << message(dir);
  dir = writeRun("replay_bad_events");
  std::ofstream(dir + "/summary.json") << R"({"agents": [{"events": [{"t": "soon"}]}]})";
  EXPECT_NE(message(dir).find("agents[0].events"), std::string::npos) << message(dir);
  std::ofstream(dir + "/summary.json") << R"({"agents": [], "mode": 3})";
  EXPECT_NE(message(dir).find("summary.json: mode"), std::string::npos) << message(dir);
}

TEST(ReplayPage, NothingInTheDataOrScriptEndsItsElement) {
  const nlohmann::json data = viz::loadReplayData(writeRun("replay_page"));
  const std::string html = viz::replayPageHtml(data, "var s = '</script><b>';");
  // Two script elements, each closed once; the name's "</script>" is escaped in data and title.
  std::size_t closes = 0;
  for (std::size_t p = html.find("</script"); p != std::string::npos;
       p = html.find("</script", p + 1)) {
    ++closes;
  }
  EXPECT_EQ(closes, 2u);
  EXPECT_NE(html.find("hand\\u003c/script>made"), std::string::npos);
  EXPECT_NE(html.find("<title>swarmplan replay: hand&lt;/script&gt;made"), std::string::npos);
  EXPECT_NE(html.find("var s = '<\\/script><b>';"), std::string::npos);
}

}  // namespace
}  // namespace swarmplan
