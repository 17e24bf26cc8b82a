// What tests that compare two runs' summary.json share: the summary without the fields that are
// measured rather than simulated (wall time, real-time factor, threads, measured CPU, perception
// stage timings), which may differ between two runs of the same flight.
#pragma once

#include <nlohmann/json.hpp>

namespace swarmplan::testing {

inline nlohmann::json withoutTiming(nlohmann::json j) {
  for (const char* k : {"wall_time_s", "real_time_factor", "threads", "cpu_ms"}) j.erase(k);
  if (j.contains("agents")) {
    for (auto& a : j["agents"]) a.erase("cpu_ms");
  }
  if (j.contains("perception")) {
    for (const char* k : {"frame_ms", "render_ms", "fuse_ms", "esdf_ms"}) j["perception"].erase(k);
  }
  return j;
}

}  // namespace swarmplan::testing
