// libFuzzer target: bytes -> YAML scenario -> config::parseScenario (load, check, build the
// world). Any input must either load or throw config::ConfigError; anything else (another
// exception, a crash, a sanitizer report) is a bug.
//
// The world is built only for maps of at most kMaxVoxels voxels with at most kMaxObstacles
// obstacles (generated and explicit) and kMaxAttempts placement attempts per generated one. The
// product's own limits admit far larger worlds (2 GiB of maps, 100000 obstacles), legal inputs
// whose ESDF and forest generation (attempts x placed obstacles) take seconds under ASan +
// coverage: a 60 x 30 x 2 m map with 800 boxes at 0.2 m took 5.7 s here (0.04 s in Release),
// near libFuzzer's 10 s per-input timeout. Larger inputs still go through every check before the
// world (parseScenarioSettings: every value, the map memory cap). The bounds admit every seed
// (fuzz/corpus/scenario_loader/: at most 300000 voxels and 150 obstacles).
#include <cstddef>
#include <cstdint>
#include <string>

#include "swarmplan/config/config_error.h"
#include "swarmplan/config/scenario_loader.h"

namespace {

constexpr double kMaxVoxels = 1.0e6;
constexpr int kMaxObstacles = 200;
constexpr int kMaxAttempts = 1000;  // the generator's default

bool worldIsSmall(const swarmplan::config::Scenario& s) {
  const double voxels =
      swarmplan::config::mapMemoryBytes(s.map, false, 0) / swarmplan::config::kMapBytesPerVoxel;
  if (voxels > kMaxVoxels) return false;
  long obstacles = static_cast<long>(s.map.obstacles.size());
  if (s.map.generator) {
    const auto& f = s.map.generator->forest;
    obstacles += static_cast<long>(f.num_boxes) + f.num_cylinders;
    if (f.max_attempts_per_obstacle > kMaxAttempts) return false;
  }
  return obstacles <= kMaxObstacles;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    swarmplan::config::Scenario s = swarmplan::config::parseScenarioSettings(text, "fuzz.yaml");
    if (!worldIsSmall(s)) return 0;
    // The rest of parseScenario.
    s.world = swarmplan::config::buildWorld(s);
    swarmplan::config::validateScenario(s);
  } catch (const swarmplan::config::ConfigError&) {
  }
  return 0;
}
