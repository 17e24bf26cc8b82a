// Flights on real PX4 autopilots (PX4 SITL with SIH physics and the Micro XRCE-DDS Agent from
// the kit, docs/px4.md): `swarmplan launch --vehicle px4`, states.csv from PX4's odometry (the
// recorder decodes every PX4 vehicle_odometry sample), each drone's tracking error measured.
// Real time: ctest -L px4 runs them one at a time. Skipped (with the reason) without the kit.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"
#include "dds_test_util.h"
#include "test_scale.h"

namespace swarmplan::testing {
namespace {

std::string kitOrEmpty() {
  const char* env = std::getenv("SWARMPLAN_PX4_KIT");
  const std::string kit = env != nullptr && *env != '\0' ? env : sourcePath("../shared/px4-sitl");
  return std::filesystem::exists(kit + "/bin/px4") ? kit : std::string();
}

#define REQUIRE_PX4_KIT(kit)                                                            \
  const std::string kit = kitOrEmpty();                                                 \
  if (kit.empty()) {                                                                    \
    GTEST_SKIP() << "no PX4 SITL kit at $SWARMPLAN_PX4_KIT or ../shared/px4-sitl: see " \
                    "docs/px4.md, 'Getting PX4 SITL'";                                  \
  }

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return in.good() ? nlohmann::json::parse(in) : nlohmann::json();
}

CliResult launchPx4(const std::string& kit, const std::string& scenario, const std::string& out,
                    const std::string& extra = "") {
  const int domain = useLoopbackDomain();
  return runCli(fmt::format(
      "launch {} --vehicle px4 --px4-kit {} --out {} --domain {} "
      "--dds-config {} --linger-s 0.5 --quiet {}",
      sourcePath(scenario), kit, out, domain, sourcePath("configs/dds/loopback.xml"), extra));
}

void expectTracked(const nlohmann::json& j) {
  ASSERT_TRUE(j["tracking_error_m"].is_object()) << j.dump(2);
  for (const auto& a : j["agents"]) {
    if (a["killed_by_launcher"].get<bool>()) continue;
    EXPECT_EQ(a["vehicle"], "px4");
    ASSERT_TRUE(a["tracking_error_m"].is_object()) << a.dump(2);
    EXPECT_GT(a["tracking_error_m"]["samples"].get<int>(), 100);
    EXPECT_GT(a["tracking_error_m"]["max"].get<double>(), 0.0);  // PX4 is not perfect
    EXPECT_LE(a["tracking_error_m"]["p99"].get<double>(),
              a["tracking_error_m"]["max"].get<double>());
  }
}

TEST(Px4Sitl, Launch3AllHomeCollisionFreeWithTrackingError) {
  REQUIRE_PX4_KIT(kit);
  const std::string out = tempDir("px4_launch3");
  // The default: the swarm secured on its domain, PX4's bridges unsecured on the next one
  // (docs/px4.md, "DDS Security"); the other PX4 flights here pass --insecure.
  const CliResult r = launchPx4(kit, "configs/scenarios/launch3.yaml", out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = readJson(out + "/summary.json");
  EXPECT_EQ(j["vehicle"], "px4");
  EXPECT_EQ(j["security"]["enabled"], true) << j["security"];
  EXPECT_TRUE(j["collision_free"].get<bool>()) << j.dump(2);
  EXPECT_TRUE(j["obstacle_collision_free"].get<bool>()) << j.dump(2);
  EXPECT_TRUE(j["all_reached_goal"].get<bool>()) << j.dump(2);
  expectTracked(j);
  for (int i = 0; i < 3; ++i) {  // each PX4 ran in its own working directory
    EXPECT_TRUE(std::filesystem::exists(fmt::format("{}/px4/px4_{}/px4.log", out, i)));
  }
  const CliResult view = runCli(fmt::format("view {}", out));  // replays like any run
  EXPECT_EQ(view.exit_code, 0) << view.output;
  EXPECT_TRUE(std::filesystem::exists(out + "/view.html"));
}

TEST(Px4Sitl, CircleOfSixAt100msDelay) {
  // Real-time PX4 flights: the sanitizer build flies launch3 and the refused arming only (its
  // agents run several times slower against PX4's own clock).
  if (swarmplan::testing::smallScale()) GTEST_SKIP() << "sanitizer build: full scale only";
  REQUIRE_PX4_KIT(kit);
  const std::string out = tempDir("px4_circle6");
  const CliResult r = launchPx4(kit, "configs/scenarios/px4_circle6.yaml", out, "--insecure");
  // Safety is asserted; liveness is not yet: with every radius widened by the 0.6 m tracking
  // bound the six drones can lock each other at the centre (5 of 6 short of their goals in one
  // clean-clone run at 8ca7236, home in others; docs/px4.md). Such a run exits 1 and says so.
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
  const nlohmann::json j = readJson(out + "/summary.json");
  EXPECT_EQ(j["delay_ms"], 100.0) << j.dump(2);
  EXPECT_TRUE(j["collision_free"].get<bool>()) << j.dump(2);
  EXPECT_EQ(r.exit_code == 0, j["all_reached_goal"].get<bool>()) << j.dump(2);
  if (!j["all_reached_goal"].get<bool>()) {
    std::cerr << "note: PX4 circle of 6: " << j["agents_short_of_goal"].size()
              << " drones short of their goals (liveness, docs/px4.md)\n";
  }
  expectTracked(j);
}

TEST(Px4Sitl, AgentKilledMidFlightIsHeldByPx4AndNotHit) {
  // Real-time PX4 flights: the sanitizer build flies launch3 and the refused arming only (its
  // agents run several times slower against PX4's own clock).
  if (swarmplan::testing::smallScale()) GTEST_SKIP() << "sanitizer build: full scale only";
  REQUIRE_PX4_KIT(kit);
  const std::string out = tempDir("px4_kill");
  // Drone 1 flies straight through the middle; its agent dies 6 s after every drone flies.
  const CliResult r = launchPx4(kit, "configs/scenarios/launch3.yaml", out,
                                "--kill-agent 1 --kill-after-s 6 --timeout-s 80 --insecure");
  const nlohmann::json j = readJson(out + "/summary.json");
  ASSERT_FALSE(j.is_null()) << r.output;
  EXPECT_TRUE(j["agents"][1]["killed_by_launcher"].get<bool>()) << j.dump(2);
  EXPECT_EQ(j["agents"][1]["states_after_death"], "PX4 odometry");
  EXPECT_TRUE(j["collision_free"].get<bool>()) << j.dump(2);  // from PX4's positions
  EXPECT_GE(j["peers_lost"].get<int>(), 1) << j.dump(2);
  // Safety, not liveness: collision_free above is computed from PX4's odometry, the dead drone's
  // hover included. Whether the others get home depends on where it stopped: a drone held on
  // the way of another (radius r + bound + hold margin, 1.3 m here) may block it (docs/px4.md).
  for (int i : {0, 2}) {
    EXPECT_EQ(j["agents"][i]["peers_lost"], 1) << i << " " << j.dump(2);
    EXPECT_NE(j["agents"][i]["exit_reason"], "vehicle_failed") << i;
  }
}

TEST(Px4Sitl, ArmingRefusedGivesAClearError) {
  REQUIRE_PX4_KIT(kit);
  const std::string out = tempDir("px4_arm_refused");
  const CliResult r = launchPx4(kit, "configs/scenarios/launch3.yaml", out,
                                "--px4-param COM_ARMABLE=0 --timeout-s 100 --insecure");
  EXPECT_NE(r.exit_code, 0) << r.output;
  const nlohmann::json a = readJson(out + "/agents/agent_0.json");
  ASSERT_TRUE(a.contains("vehicle_error")) << a.dump(2);
  EXPECT_NE(a["vehicle_error"].get<std::string>().find("arming refused by PX4"), std::string::npos)
      << a.dump(2);
  EXPECT_NE(r.output.find("agent 0 failed: exit code 5"), std::string::npos) << r.output;
}

TEST(Px4Sitl, WithoutTheKitLaunchSaysHowToBuildIt) {
  const std::string out = tempDir("px4_nokit");
  const CliResult r = runCli(fmt::format("launch {} --vehicle px4 --px4-kit {}/nowhere --out {}",
                                         sourcePath("configs/scenarios/launch3.yaml"), out, out));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("make px4_sitl sihsim_quadx"), std::string::npos) << r.output;
}

TEST(Px4Msgs, TheVendoredDefinitionsAreTheKits) {
  REQUIRE_PX4_KIT(kit);
  for (const auto& e : std::filesystem::directory_iterator(sourcePath("msg/px4"))) {
    if (e.path().extension() != ".msg") continue;
    std::string theirs = kit + "/msg/versioned/" + e.path().filename().string();
    if (!std::filesystem::exists(theirs)) theirs = kit + "/msg/" + e.path().filename().string();
    std::ifstream a(e.path()), b(theirs);
    ASSERT_TRUE(b.good()) << theirs;
    const std::string mine((std::istreambuf_iterator<char>(a)), {});
    const std::string kits((std::istreambuf_iterator<char>(b)), {});
    EXPECT_EQ(mine, kits) << e.path() << " differs from " << theirs;
  }
}

}  // namespace
}  // namespace swarmplan::testing
