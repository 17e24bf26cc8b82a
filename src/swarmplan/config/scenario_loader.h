// YAML -> Scenario. Rejects unknown keys, wrong types, missing required values and out-of-range
// values with a ConfigError whose message is "FILE:LINE: KEY.PATH: what is wrong (allowed: ...)".
#pragma once

#include <string>

#include "swarmplan/config/config_error.h"
#include "swarmplan/config/scenario.h"

namespace swarmplan::config {

/// The grids of a run may take at most this much memory (2 GiB); larger maps are refused at load.
inline constexpr double kMapMemoryCapBytes = 2.0 * 1024 * 1024 * 1024;
/// Bytes per voxel of the ground-truth maps: inflated occupancy (1), the ESDF's occupancy (1) and
/// its three float fields (12), rounded up.
inline constexpr double kMapBytesPerVoxel = 14;
/// Bytes per voxel of one drone's fused map with perception (log-odds, flags, touched list, own
/// occupancy, inflation and ESDF), rounded up.
inline constexpr double kFusedBytesPerVoxel = 24;
/// vehicle.mass_kg: the simulated vehicle's fixed thrust (sim::VehicleParams, 28.84 N) must lift
/// it with a margin (and a_max_mps2 <= thrust / mass - g is checked beside it).
inline constexpr double kMinMassKg = 0.01;
inline constexpr double kMaxMassKg = 2.5;
/// vehicle.inertia_kgm2, each principal moment: below, nothing physical (a 10 g body of 3 cm);
/// above, the attitude loop saturates its fixed moment limits and tracking degrades (launch3
/// flown by sim: worst tracking error 2.1 cm at the default inertia and at 0.02 (and at 1e-5),
/// 6.5 cm at 0.03, 12 cm at 0.04; at 0.05 a drone strays 0.98 m and misses its goal).
inline constexpr double kMinInertiaKgm2 = 1e-5;
inline constexpr double kMaxInertiaKgm2 = 0.02;
/// Longest scenario name (bytes of UTF-8).
inline constexpr std::size_t kMaxNameBytes = 200;

/// Estimated memory of a run's maps: voxels x (kMapBytesPerVoxel + kFusedBytesPerVoxel per drone
/// with perception).
[[nodiscard]] double mapMemoryBytes(const MapSpec& map, bool perception, std::size_t agents);
/// Throws ConfigError when `s` flown with perception on (a fused map per drone) would exceed
/// kMapMemoryCapBytes: for callers that turn perception on after loading (sim --perception on,
/// bench's perception axis); the loader checked the scenario's own setting.
void requirePerceptionMapMemory(const Scenario& s);

/// Loads, validates and builds the world of a scenario file. Throws ConfigError (also for a
/// duplicate key, a second YAML document, a name that is not printable UTF-8, bounds beyond
/// +-100 km, maps over kMapMemoryCapBytes, a directory, a file over the input limits of
/// input_limits.h, and running out of memory while reading it).
Scenario loadScenario(const std::string& path);
/// Same from YAML text; `source` names it in messages.
Scenario parseScenario(const std::string& yaml_text, const std::string& source);
/// parseScenario up to building the world: every value read and checked (also the map memory
/// cap), `world` still empty. parseScenario = this, then buildWorld and validateScenario (the
/// scenario-loader fuzz target bounds the world's work in between).
Scenario parseScenarioSettings(const std::string& yaml_text, const std::string& source);
/// Builds the world of `scenario.map` (seeded generator + explicit obstacles). Throws ConfigError
/// when the generator cannot satisfy the request.
map::WorldMap buildWorld(const Scenario& scenario);
/// Checks that starts/goals are inside the bounds, out of obstacles and apart. Throws ConfigError.
void validateScenario(const Scenario& scenario);

}  // namespace swarmplan::config
