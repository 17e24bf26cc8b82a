// The Agent's counters (swarm/agent_stats.h): the event kinds' name table, which the run
// summaries write and the replay reads back, and the recording functions.
#include "swarmplan/swarm/agent_stats.h"

#include <gtest/gtest.h>

#include <string>

#include "swarmplan/setup/agent_stats_json.h"

namespace swarmplan::swarm {
namespace {

TEST(AgentStats, EventKindNamesAreTheSummaryStringsAndRoundTrip) {
  // The names are the text of summary.json's "events": changing one changes every output.
  EXPECT_EQ(enumName(AgentEventKind::kDelayCheckFailure), "delay_check_failure");
  EXPECT_EQ(enumName(AgentEventKind::kEmergencyStop), "emergency_stop");
  EXPECT_EQ(enumName(AgentEventKind::kGiveWay), "give_way");
  EXPECT_EQ(enumName(AgentEventKind::kPeerFlagged), "peer_flagged");
  ASSERT_EQ(EnumNames<AgentEventKind>::table.size(), 4u);
  for (const auto& nv : EnumNames<AgentEventKind>::table) {
    const auto back = parseEnum<AgentEventKind>(nv.name);
    ASSERT_TRUE(back.has_value()) << nv.name;
    EXPECT_EQ(*back, nv.value);
  }
  EXPECT_FALSE(parseEnum<AgentEventKind>("detour").has_value());
  EXPECT_FALSE(parseEnum<AgentEventKind>("").has_value());
}

TEST(AgentStats, RecordingAnEventCountsItsKindOnly) {
  AgentStats st;
  recordEvent(&st, 1.5, AgentEventKind::kGiveWay);
  recordEvent(&st, 2.0, AgentEventKind::kEmergencyStop);
  recordEvent(&st, 2.5, AgentEventKind::kGiveWay);
  EXPECT_EQ(st.give_ways, 2);
  EXPECT_EQ(st.emergency_stops, 1);
  EXPECT_EQ(st.delay_check_failures, 0);
  ASSERT_EQ(st.events.size(), 3u);
  EXPECT_EQ(st.events[1].kind, AgentEventKind::kEmergencyStop);
  EXPECT_DOUBLE_EQ(st.events[2].t_s, 2.5);
  recordEvent(&st, 3.0, AgentEventKind::kDelayCheckFailure);
  EXPECT_EQ(st.delay_check_failures, 1);
}

TEST(AgentStats, SummaryJsonWritesEventKindsByName) {
  AgentStats st;
  recordEvent(&st, 0.25, AgentEventKind::kDelayCheckFailure);
  recordEvent(&st, 0.5, AgentEventKind::kGiveWay);
  const nlohmann::json j = setup::toJson(st);
  ASSERT_EQ(j["events"].size(), 2u);
  EXPECT_EQ(j["events"][0]["kind"], "delay_check_failure");
  EXPECT_EQ(j["events"][1]["kind"], "give_way");
  EXPECT_EQ(j["events"][1].dump(), R"({"kind":"give_way","t":0.5})");
  EXPECT_EQ(j["delay_check_failures"], 1);
}

TEST(AgentStats, PlanFailuresAreCountedByClassAndKeepTheLastText) {
  AgentStats st;
  recordPlanFailure(&st, "no path", "no path: blocked");
  recordPlanFailure(&st, "off knot grid", "off the grid");
  recordPlanFailure(&st, "no path", "no path: still blocked");
  EXPECT_EQ(st.plan_failures, 3);
  EXPECT_EQ(st.plan_failures_by_reason.at("no path"), 2);
  EXPECT_EQ(st.plan_failures_by_reason.at("off knot grid"), 1);
  EXPECT_EQ(st.last_failure, "no path: still blocked");
}

TEST(AgentStats, APlanCallAddsItsComputeAndCpuTime) {
  AgentStats st;
  planner::PlanResult r;
  r.timing.cpu_ms = 4.0;
  recordPlanCall(&st, 0.012, r);
  recordPlanCall(&st, 0.02, r);
  EXPECT_EQ(st.replans, 2);
  ASSERT_EQ(st.compute_ms.size(), 2u);
  EXPECT_DOUBLE_EQ(st.compute_ms[0], 12.0);
  EXPECT_DOUBLE_EQ(st.plan_cpu_ms, 8.0);
}

TEST(AgentStats, LatencyClampsNegativeOnesAndCountsThoseBeyondTheWindow) {
  AgentStats st;
  recordLatency(&st, 0.03, 0, false);
  recordLatency(&st, -0.01, 1, false);
  recordLatency(&st, 0.4, 1, true);
  ASSERT_EQ(st.latency_ms.size(), 3u);
  EXPECT_DOUBLE_EQ(st.latency_ms[0], 30.0);
  EXPECT_DOUBLE_EQ(st.latency_ms[1], 0.0);
  EXPECT_EQ(st.negative_latencies, 1);
  EXPECT_EQ(st.late_beyond_dc, 1);
}

TEST(AgentStats, TheWindowKeepsItsLargestValue) {
  AgentStats st;
  recordWindow(&st, 0.2);
  recordWindow(&st, 0.35);
  recordWindow(&st, 0.25);
  EXPECT_DOUBLE_EQ(st.delta_dc_final_ms, 250.0);
  EXPECT_DOUBLE_EQ(st.delta_dc_max_ms, 350.0);
}

}  // namespace
}  // namespace swarmplan::swarm
