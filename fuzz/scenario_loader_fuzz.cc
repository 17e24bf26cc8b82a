// libFuzzer target: bytes -> YAML scenario -> config::parseScenario (load, check, build the
// world). Any input must either load or throw config::ConfigError; anything else (another
// exception, a crash, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "swarmplan/config/config_error.h"
#include "swarmplan/config/scenario_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)swarmplan::config::parseScenario(text, "fuzz.yaml");
  } catch (const swarmplan::config::ConfigError&) {
  }
  return 0;
}
