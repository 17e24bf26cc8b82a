// YAML -> Scenario. Rejects unknown keys, wrong types, missing required values and out-of-range
// values with a ConfigError whose message is "FILE:LINE: KEY.PATH: what is wrong (allowed: ...)".
#pragma once

#include <string>

#include "swarmplan/config/config_error.h"
#include "swarmplan/config/scenario.h"

namespace swarmplan::config {

/// Loads, validates and builds the world of a scenario file. Throws ConfigError.
Scenario loadScenario(const std::string& path);
/// Same from YAML text; `source` names it in messages.
Scenario parseScenario(const std::string& yaml_text, const std::string& source);
/// Builds the world of `scenario.map` (seeded generator + explicit obstacles). Throws ConfigError
/// when the generator cannot satisfy the request.
map::WorldMap buildWorld(const Scenario& scenario);
/// Checks that starts/goals are inside the bounds, out of obstacles and apart. Throws ConfigError.
void validateScenario(const Scenario& scenario);

}  // namespace swarmplan::config
