// libFuzzer target: bytes -> a scenario file on disk -> the scenario loader under input limits
// chosen by the input's first byte. Checks the bounds of config/input_limits.h, not just that
// nothing crashes:
//  - a file over the size cap is refused with the size-cap message, whatever it holds (the cap
//    is checked before a byte is parsed);
//  - a scenario that loads has at most max_nodes YAML nodes and nests at most max_depth levels
//    (counted here again on the loaded document);
//  - anything else is a config::ConfigError; another exception, a crash or a sanitizer report
//    is a bug.
// The file is read by config::readInputFile and parsed by parseScenarioSettings, as loadScenario
// does; the world is not built (the limits are the subject; fuzz_scenario_loader builds small
// worlds).
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "swarmplan/config/config_error.h"
#include "swarmplan/config/input_limits.h"
#include "swarmplan/config/scenario_loader.h"

namespace {

using swarmplan::config::inputLimits;

/// Value nodes of `n` (keys not counted, aliases counted at each use, as the loader's key check
/// walks them), stopping past `cap`; the deepest list or mapping level in *depth.
std::uint64_t countNodes(const YAML::Node& n, int level, int* depth, std::uint64_t cap) {
  if ((n.IsSequence() || n.IsMap()) && level > *depth) *depth = level;
  std::uint64_t count = 1;
  if (n.IsSequence()) {
    for (const auto& c : n) {
      if (count > cap) break;
      count += countNodes(c, level + 1, depth, cap);
    }
  } else if (n.IsMap()) {
    for (const auto& kv : n) {
      if (count > cap) break;
      count += countNodes(kv.second, level + 1, depth, cap);
    }
  }
  return count;
}

const std::string& path() {
  static const std::string p = "/tmp/swarmplan_fuzz_input_" + std::to_string(getpid()) + ".yaml";
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // First byte: low 2 bits pick the size cap (below the input, at it, above it), the rest the
  // node cap (16..1000).
  const std::size_t body = size - 1;
  const std::uint8_t pick = data[0];
  swarmplan::config::InputLimits limits;
  switch (pick & 3) {
    case 0: limits.max_bytes = body / 2; break;
    case 1: limits.max_bytes = body; break;
    default: limits.max_bytes = body + 1000; break;
  }
  limits.max_nodes = 16 + (pick >> 2) * 16;
  inputLimits() = limits;
  const std::string text(reinterpret_cast<const char*>(data) + 1, body);
  {
    std::ofstream out(path(), std::ios::binary | std::ios::trunc);
    out << text;
  }
  try {
    // The loader's own reading (loadScenario without building the world).
    (void)swarmplan::config::parseScenarioSettings(
        swarmplan::config::readInputFile(path(), "scenario"), path());
    // Loaded: within the caps.
    if (body > limits.max_bytes) std::abort();
    int depth = 0;
    if (countNodes(YAML::Load(text), 1, &depth, limits.max_nodes + 1) > limits.max_nodes) {
      std::abort();
    }
    if (depth > limits.max_depth) std::abort();
  } catch (const swarmplan::config::ConfigError& e) {
    // The size-cap messages are "PATH: N bytes is over the input size cap ..." and "PATH: more
    // than N bytes: over the input size cap ..." (no line: nothing was parsed); the input's own
    // text can appear in other messages, after "PATH:LINE:".
    const std::string msg = e.what();
    const std::string head = path() + ": ";
    const std::string rest = msg.rfind(head, 0) == 0 ? msg.substr(head.size()) : std::string();
    const bool cap_message =
        (rest.rfind("more than ", 0) == 0 || (!rest.empty() && rest[0] >= '0' && rest[0] <= '9')) &&
        rest.find(" over the input size cap") != std::string::npos;
    if ((body > limits.max_bytes) != cap_message) std::abort();  // the cap, and only the cap
  }
  return 0;
}
