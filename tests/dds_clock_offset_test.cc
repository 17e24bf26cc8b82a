// Clocks that disagree over real DDS (docs/design.md section 4, "Clocks that disagree"):
// `swarmplan launch` injects each drone's network.clock_offset_ms into its agent process
// (agent --clock-offset-ms); every agent measures its peers NTP-style before its first plan. One
// clock 1 s ahead (limit agent.clock_offset_limit_ms 250 ms): every drone exits 6 naming the
// peer and the offset, and nothing flies. Clocks within the limit: the swarm flies, every
// estimate's bound holds the injected truth.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_test_util.h"
#include "dds_test_util.h"
#include "test_scale.h"

namespace swarmplan::testing {
namespace {

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return in.good() ? nlohmann::json::parse(in) : nlohmann::json::object();
}

CliResult launch(const std::string& scenario, const std::string& out) {
  return runCli(fmt::format(
      "launch {} --out {} --domain {} --dds-config {} --timeout-s {} --plan-budget-ms {} "
      "--linger-s 0.5 --quiet --insecure",
      sourcePath("configs/scenarios/clock/" + scenario), out, useLoopbackDomain(),
      sourcePath("configs/dds/loopback.xml"), scaled(40, 90), scaled(100, 400)));
}

TEST(DdsClockOffset, APeerProvenBeyondTheLimitStopsEveryDroneWithExit6NamingIt) {
  const std::string out = tempDir("clock_beyond");
  const CliResult r = launch("launch3_one_1s_ahead.yaml", out);  // drone 0: +1000 ms
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const nlohmann::json j = readJson(out + "/summary.json");
  EXPECT_TRUE(j["collision_free"].get<bool>()) << j.dump(2);
  EXPECT_EQ(j["agents_died"], nlohmann::json::array());  // each ended as a flight outcome
  ASSERT_EQ(j["agents"].size(), 3u);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(::testing::Message() << "drone " << i);
    const nlohmann::json a = readJson(fmt::format("{}/agents/agent_{}.json", out, i));
    EXPECT_EQ(a.value("exit_code", -1), 6) << a.dump(2);
    EXPECT_EQ(a.value("exit_reason", ""), "clock_offset");
    EXPECT_EQ(a.value("replans", -1), 0);  // no plan: it was found before the first one
    const auto& beyond = a["clock_beyond_limit"];
    ASSERT_TRUE(beyond.is_object()) << a.dump(2);
    // Drones 1 and 2 name drone 0, 1 s ahead of them; drone 0 names one of them, 1 s behind.
    const int peer = beyond["peer"].get<int>();
    const double truth_ms = i == 0 ? -1000.0 : 1000.0;
    if (i != 0) EXPECT_EQ(peer, 0);
    EXPECT_NE(peer, i);
    EXPECT_LE(std::abs(beyond["offset_ms"].get<double>() - truth_ms),
              beyond["bound_ms"].get<double>() + 1e-6)
        << beyond.dump();
    EXPECT_DOUBLE_EQ(beyond["limit_ms"].get<double>(), 250.0);
    // Said in the agent's log and in the launcher's output, with the peer and the offset.
    const std::string says = fmt::format("clock of drone {} is {:.0f} ± ", peer,
                                         beyond["offset_ms"].get<double>());
    EXPECT_NE(readAll(fmt::format("{}/agents/agent_{}.log", out, i)).find(says),
              std::string::npos);
    EXPECT_NE(r.output.find(fmt::format("drone {} did not reach its goal: clock offset beyond the "
                                        "limit: {}",
                                        i, says)),
              std::string::npos)
        << r.output;
    // Nothing flew: every drone still where it started.
    EXPECT_LT(j["agents"][static_cast<std::size_t>(i)]["path_length_m"].get<double>(), 0.05);
  }
}

TEST(DdsClockOffset, ClocksWithinTheLimitAreMeasuredBeforeTheFirstPlanAndTheSwarmFlies) {
  const std::string out = tempDir("clock_within");
  const CliResult r = launch("launch3_offsets_within.yaml", out);  // +100, 0, -100 ms
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = readJson(out + "/summary.json");
  EXPECT_TRUE(j["collision_free"].get<bool>()) << j.dump(2);
  EXPECT_TRUE(j["all_reached_goal"].get<bool>());
  const double injected_ms[] = {100.0, 0.0, -100.0};
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(::testing::Message() << "drone " << i);
    const nlohmann::json a = readJson(fmt::format("{}/agents/agent_{}.json", out, i));
    EXPECT_EQ(a.value("exit_code", -1), 0);
    EXPECT_TRUE(a["clock_beyond_limit"].is_null());
    EXPECT_DOUBLE_EQ(a.value("clock_offset_ms", 0.0), injected_ms[i]);
    EXPECT_EQ(a.value("clock_unmeasured_at_start", -1), 0);  // every peer measured first
    ASSERT_EQ(a["clock_offsets"].size(), 2u) << a.dump(2);
    for (const auto& e : a["clock_offsets"]) {
      const int k = e["peer"].get<int>();
      const double truth = injected_ms[k] - injected_ms[i];
      EXPECT_LE(std::abs(e["offset_ms"].get<double>() - truth), e["bound_ms"].get<double>() + 1e-6)
          << e.dump();
    }
  }
}

}  // namespace
}  // namespace swarmplan::testing
