// libFuzzer target: bytes -> YAML benchmark suite -> bench::parseSuite. Any input must either
// load or throw config::ConfigError (scenario files named by the input are looked up relative to
// a directory that holds none).
#include <cstddef>
#include <cstdint>
#include <string>

#include "swarmplan/bench/suite.h"
#include "swarmplan/config/config_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)swarmplan::bench::parseSuite(text, "/nonexistent/fuzz_suite.yaml");
  } catch (const swarmplan::config::ConfigError&) {
  }
  return 0;
}
