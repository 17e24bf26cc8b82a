// What a drone accepts from the radio, configured from a scenario and flown: the inbound keys
// and the roster, and circle10 with jitter beyond δ_DC, which collides with the fixed check and
// not with the adaptive one (the validator, the roster, the order, the rate limit and loss
// recovery on their own are in inbound_test.cc).
#include <gtest/gtest.h>

#include <optional>

#include "early_back_end.h"
#include "sim_scenes.h"
#include "swarmplan/config/config_error.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/run/scenario_run.h"
#include "swarmplan/setup/drone_options.h"
#include "test_scale.h"

namespace swarmplan {
namespace {

using testing::kJitteryCircle;

TEST(InboundConfig, KeysAndRoster) {
  const config::Scenario on = config::parseScenario(kJitteryCircle, "a.yaml");
  EXPECT_TRUE(on.delay_check.adaptive.enabled);              // default on
  EXPECT_DOUBLE_EQ(on.agent.republish_period_s, 0.5);  // default 0.5 s (README)
  const swarm::AgentOptions a = setup::agentOptions(on, 3);
  EXPECT_EQ(a.peers.check.roster.size(), 10u);
  EXPECT_DOUBLE_EQ(a.peers.check.v_max_mps, 2.0);
  EXPECT_DOUBLE_EQ(a.peers.check.a_max_mps2, 4.0);  // the brake's deceleration
  const std::string text =
      std::string(kJitteryCircle) +
      "\n"
      "delay_check: {mode: cdd, delta_dc_ms: 100, adaptive: off, "
      "adaptive_max_ms: 300, adaptive_margin_ms: 30}\n"
      "agent: {republish_period_s: 0.25}\n";
  // (a second `delay_check` key would be a duplicate: build the text without the first one)
  std::string yaml = text;
  yaml.erase(yaml.find("delay_check: {mode: cdd, delta_dc_ms: 100}\n"),
             std::string("delay_check: {mode: cdd, delta_dc_ms: 100}\n").size());
  const config::Scenario off = config::parseScenario(yaml, "b.yaml");
  EXPECT_FALSE(off.delay_check.adaptive.enabled);
  EXPECT_DOUBLE_EQ(off.delay_check.adaptive.max_window_s, 0.3);
  EXPECT_DOUBLE_EQ(off.delay_check.adaptive.margin_s, 0.03);
  EXPECT_DOUBLE_EQ(off.agent.republish_period_s, 0.25);
  std::string bad = yaml;
  bad.replace(bad.find("adaptive: off"), 13, "adaptive: maybe");
  EXPECT_THROW(config::parseScenario(bad, "c.yaml"), config::ConfigError);
}

TEST(InboundSim, AdaptiveDelayCheckAvoidsTheJitterCollision) {
  if (testing::smallScale()) GTEST_SKIP() << "circle10 flights: full scale only";
  config::Scenario s = config::parseScenario(kJitteryCircle, "circle10_jitter60.yaml");
  // The stages yield_rest_points, peer_detours and waiting make these collisions rarer (none in seeds 1..12); off,
  // the swarm flies as when the case was found.
  testing::useEarlyBackEnd(s);
  run::RunOptions o;
  // The fixed δ_DC (100 ms against latencies up to 140 ms) collides in some seeds (1 in 8 at
  // 3ab3d25, 2 in 6 at the helper's branch): find the first, then fly it with the adaptive one.
  std::optional<run::RunOutcome> fixed;
  for (std::uint64_t seed = 1; seed <= 12 && !fixed; ++seed) {
    s.simulation.seed = seed;
    s.delay_check.adaptive.enabled = false;
    run::RunOutcome r = run::runSimulation(s, o);
    if (!r.result.metrics.collisionFree()) fixed = std::move(r);
  }
  ASSERT_TRUE(fixed.has_value()) << "no seed in 1..12 collides with the fixed check";
  SCOPED_TRACE(::testing::Message() << "seed " << s.simulation.seed);
  EXPECT_GT(fixed->summary["inbound"]["late_beyond_dc"].get<int>(), 0);
  s.delay_check.adaptive.enabled = true;
  const run::RunOutcome adaptive = run::runSimulation(s, o);
  EXPECT_TRUE(adaptive.result.metrics.collisionFree());
  // Late only while it learns (the first messages, e.g. every drone's hover at t = 0).
  EXPECT_LT(100 * adaptive.summary["inbound"]["late_beyond_dc"].get<int>(),
            fixed->summary["inbound"]["late_beyond_dc"].get<int>());
  EXPECT_GT(adaptive.summary["inbound"]["delta_dc_ms"]["max"].get<double>(), 140.0);
}

}  // namespace
}  // namespace swarmplan
