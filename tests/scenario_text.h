// The smallest valid scenario, for the loader's tests to add one section to.
#pragma once

#include <string>

namespace swarmplan::config::testing {

/// A 10 x 10 x 2 m room and two drones crossing it.
inline const std::string kTwoDrones = R"(
map:
  bounds: {min: [0, 0, 0], max: [10, 10, 2]}
agents:
  - {start: [1, 1, 1], goal: [9, 9, 1]}
  - {start: [1, 9, 1], goal: [9, 1, 1]}
)";

}  // namespace swarmplan::config::testing
