// Scenario texts shared by a module's tests and the apps tests that fly the same scene
// through the CLI or the DDS layer (swarm_sim_test.cc and perception_swarm_test.cc with
// cli_sim_test.cc; inbound_sim_test.cc with inbound_recorder_test.cc).
#pragma once

#include <fmt/format.h>

#include <string>

namespace swarmplan::testing {

// `drones` evenly spaced on a circle of radius 4 m, each flying to the antipodal point, all
// planning in step (no start stagger), fixed compute, 300 ms one-way delay.
inline std::string inStepCircle(int drones) {
  return fmt::format(R"(
name: in_step_{}
map:
  bounds: {{min: [-6, -6, 0], max: [6, 6, 2]}}
  resolution_m: 0.2
vehicle: {{radius_m: 0.2, v_max_mps: 2.0, a_max_mps2: 2.0}}
agents:
  circle: {{count: {}, radius_m: 4.0, z_m: 1.0, center: [0, 0]}}
network: {{delay_ms: 300}}
simulation: {{time_limit_s: 30, compute_model: fixed, start_stagger_s: 0}}
)",
                     drones, drones);
}

// Two drones head-on in free space, 100 ms delay.
inline constexpr const char* kHeadOn = R"(
name: head_on
map: {bounds: {min: [-8, -4, 0], max: [8, 4, 2]}}
agents:
  - {start: [-6, 0, 1], goal: [6, 0, 1]}
  - {start: [6, 0.3, 1], goal: [-6, 0.3, 1]}
network: {delay_ms: 100}
simulation: {time_limit_s: 30}
)";

// Two drones swapping sides through a row of pillars they cannot see from the start.
inline constexpr const char* kPillars = R"(
name: pillars
map:
  bounds: {min: [-9, -4, 0], max: [9, 4, 2]}
  obstacles:
    - {type: cylinder, center: [0, 0], radius_m: 0.4, z_min_m: 0, z_max_m: 2}
    - {type: cylinder, center: [0, 1.8], radius_m: 0.4, z_min_m: 0, z_max_m: 2}
    - {type: cylinder, center: [0, -1.8], radius_m: 0.4, z_min_m: 0, z_max_m: 2}
    - {type: box, min: [3, -0.5, 0], max: [3.6, 0.5, 2]}
    - {type: box, min: [-3.6, -0.5, 0], max: [-3, 0.5, 2]}
agents:
  - {start: [-8, 0.3, 1], goal: [8, 0.3, 1]}
  - {start: [8, -0.3, 1], goal: [-8, -0.3, 1]}
network: {delay_ms: 50}
perception: {enabled: on, camera: {range_m: 4}}
simulation: {time_limit_s: 40}
)";

// The defect of issue 14: circle10, 80 ms delay + uniform jitter up to 60 ms, δ_DC configured
// at 100 ms: messages up to 140 ms late. Seed 2 collided (all and cdd) with the fixed check.
inline constexpr const char* kJitteryCircle = R"(
name: circle10_jitter60
map: {bounds: {min: [-12, -12, 0], max: [12, 12, 2]}, resolution_m: 0.2}
vehicle: {radius_m: 0.2, v_max_mps: 2.0, a_max_mps2: 2.0}
agents:
  circle: {count: 10, radius_m: 10.0, z_m: 1.0, center: [0, 0]}
network: {delay_ms: 80, jitter_ms: 60, jitter: uniform}
delay_check: {mode: cdd, delta_dc_ms: 100}
simulation: {time_limit_s: 60, compute_model: fixed, seed: 3}
)";

}  // namespace swarmplan::testing
