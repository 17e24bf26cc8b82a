// The scenario's parameter reference and the CLI's --set overrides, both read from the tables
// declared beside the options structs (common/params.h): planner (planner_options.h),
// optimizer (bspline_optimizer.h, cost_options.h), agent (agent.h, give_way.h), delay_check
// (delay_check.h, latency_monitor.h, scenario.h) and perception (scenario.h, with its
// subsections perception.camera and perception.fusion: depth_camera.h, fused_map.h).
#pragma once

#include <string>

#include "swarmplan/config/scenario.h"

namespace swarmplan::config {

/// docs/parameters.md: one table per section (key, default, allowed, unit, description); the
/// defaults are the structs' own.
[[nodiscard]] std::string parametersMarkdown();

/// The same as a YAML scenario fragment with every default and its range and doc as comments.
[[nodiscard]] std::string parametersYaml();

/// Applies "section.key=value" (value in YAML: 0.3, on, cdd, [topo, waiting]; the section of a
/// subsection's key is its path: perception.camera.fov_deg=100) to `s` through the section's
/// table, with the loader's checks. Throws ConfigError naming the key otherwise, leaving `s` as
/// it was.
void applySetting(Scenario& s, const std::string& assignment);

}  // namespace swarmplan::config
