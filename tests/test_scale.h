// Heavy tests shrink under sanitizers: SWARMPLAN_TEST_SCALE=small (set by `make test-asan`).
#pragma once

#include <cstdlib>
#include <string>

namespace swarmplan::testing {

inline bool smallScale() {
  const char* v = std::getenv("SWARMPLAN_TEST_SCALE");
  return v != nullptr && std::string(v) == "small";
}
inline int scaled(int full, int small) { return smallScale() ? small : full; }

}  // namespace swarmplan::testing
