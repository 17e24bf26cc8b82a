// The parameter tables (common/params.h) as the single source of the scenario's keys: the
// generated reference is current, the defaults a YAML user flies are the library's, every
// default reads back as itself, and --set goes through the same rows.
#include <gtest/gtest.h>

#include "scenario_text.h"

#include <fstream>
#include <sstream>
#include <string>

#include "swarmplan/config/parameters.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/setup/drone_options.h"

namespace swarmplan::config {
namespace {

const std::string& kTwo = testing::kTwoDrones;

TEST(Parameters, ReferenceIsCurrent) {
  std::ifstream in(std::string(SWARMPLAN_SOURCE_DIR) + "/docs/parameters.md");
  ASSERT_TRUE(in) << "docs/parameters.md is missing";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), parametersMarkdown())
      << "docs/parameters.md is stale: run build/swarmplan params --markdown > docs/parameters.md";
}

/// Every row of `table` shows the same value on `a` and `b`; the rows that differ are listed.
template <typename T>
std::string differences(const ParamTable<T>& table, const T& a, const T& b) {
  std::string out;
  for (const auto& p : table.rows()) {
    const std::string va = paramValueText(p, a), vb = paramValueText(p, b);
    if (va != vb) out += p.name + ": " + va + " vs " + vb + "; ";
  }
  return out;
}

TEST(Parameters, AYamlUserFliesTheLibrarysDefaults) {
  const Scenario s = parseScenario(kTwo, "two.yaml");
  const planner::PlannerOptions p = setup::plannerOptions(s);
  EXPECT_EQ(differences(planner::plannerParams(), p, planner::PlannerOptions{}), "");
  EXPECT_EQ(differences(optim::optimizerParams(), p.optimizer, optim::OptimizerOptions{}), "");
  EXPECT_EQ(p.astar.max_expansions, planner::PlannerOptions{}.astar.max_expansions);
  EXPECT_DOUBLE_EQ(p.nominalSpeedMps(), planner::PlannerOptions{}.nominalSpeedMps());
  EXPECT_DOUBLE_EQ(p.nominalAccelMps2(), planner::PlannerOptions{}.nominalAccelMps2());
  const swarm::AgentOptions a = setup::agentOptions(s, 0);
  EXPECT_EQ(differences(swarm::agentParams(), a, swarm::AgentOptions{}), "");
  EXPECT_EQ(differences(swarm::delayCheckParams(), a.delay_check, swarm::DelayCheckOptions{}), "");
  EXPECT_EQ(differences(swarm::adaptiveDelayParams(), a.adaptive, swarm::AdaptiveDelayOptions{}),
            "");
  // And the setting that is not the library's: the check field's allowance with perception.
  const Scenario perceiving = parseScenario(kTwo + "perception: on\n", "p.yaml");
  EXPECT_NE(differences(optim::optimizerParams(), setup::plannerOptions(perceiving).optimizer,
                        optim::OptimizerOptions{}),
            "");
}

/// Each row's default written back as YAML reads as the same value (units and scales agree).
TEST(Parameters, EveryDefaultReadsBackAsItself) {
  const Scenario d;
  for (const auto& p : planner::plannerParams().rows()) {
    const std::string text = paramValueText(p, d.planner);
    const Scenario t = parseScenario(kTwo + "planner:\n  " + p.name + ": " + text + "\n", "t");
    EXPECT_EQ(paramValueText(p, t.planner), text) << p.name;
  }
  for (const auto& p : optim::optimizerParams().rows()) {
    const std::string text = paramValueText(p, d.planner.optimizer);
    const Scenario t = parseScenario(kTwo + "optimizer:\n  " + p.name + ": " + text + "\n", "t");
    EXPECT_EQ(paramValueText(p, t.planner.optimizer), text) << p.name;
  }
  for (const auto& p : swarm::agentParams().rows()) {
    const std::string text = paramValueText(p, d.agent);
    const Scenario t = parseScenario(kTwo + "agent:\n  " + p.name + ": " + text + "\n", "t");
    EXPECT_EQ(paramValueText(p, t.agent), text) << p.name;
  }
  for (const auto& p : delayCheckSpecParams().rows()) {
    if (p.kind == ParamKind::kOptionalNumber) continue;  // unset: the key is absent
    const std::string text = paramValueText(p, d.delay_check);
    const Scenario t = parseScenario(kTwo + "delay_check:\n  " + p.name + ": " + text + "\n", "t");
    EXPECT_EQ(paramValueText(p, t.delay_check), text) << p.name;
  }
}

TEST(Parameters, SetGoesThroughTheTableWithTheLoadersChecks) {
  Scenario s = parseScenario(kTwo, "two.yaml");
  applySetting(s, "delay_check.adaptive_margin_ms=30");
  EXPECT_DOUBLE_EQ(s.delay_check.adaptive.margin_s, 0.03);
  applySetting(s, "planner.candidates=[topo, waiting]");
  EXPECT_EQ(s.planner.pipeline.candidates.size(), 2u);
  applySetting(s, "optimizer.lambda_swarm=10");
  EXPECT_DOUBLE_EQ(s.planner.optimizer.cost.lambda_swarm, 10.0);
  const auto error = [&](const std::string& a) {
    try {
      applySetting(s, a);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("agent.horizon_m=0.5").find("out of range"), std::string::npos);
  EXPECT_NE(error("agent.speed=3").find("no parameter agent.speed"), std::string::npos);
  EXPECT_NE(error("planner.solve=[slower]").find("must start with a solve step"),
            std::string::npos);
  EXPECT_NE(error("horizon").find("section.key=value"), std::string::npos);
}

}  // namespace
}  // namespace swarmplan::config
