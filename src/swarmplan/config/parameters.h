// The scenario's parameter reference and the CLI's --set overrides, both read from the tables
// declared beside the options structs (common/params.h): planner (planner_options.h),
// optimizer (bspline_optimizer.h, cost_options.h), agent (agent.h, give_way.h) and delay_check
// (delay_check.h, latency_monitor.h, scenario.h).
#pragma once

#include <string>

#include "swarmplan/config/scenario.h"

namespace swarmplan::config {

/// docs/parameters.md: one table per section (key, default, allowed, unit, description); the
/// defaults are the structs' own.
[[nodiscard]] std::string parametersMarkdown();

/// The same as a YAML scenario fragment with every default and its range and doc as comments.
[[nodiscard]] std::string parametersYaml();

/// Applies "section.key=value" (value in YAML: 0.3, on, cdd, [topo, waiting]) to `s` through the
/// section's table, with the loader's checks. Throws ConfigError naming the key otherwise.
void applySetting(Scenario& s, const std::string& assignment);

}  // namespace swarmplan::config
