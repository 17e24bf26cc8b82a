// Helpers of the DDS tests: loopback-only configuration, a domain id of this test process, the
// sample message, and waiting with a timeout.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "swarmplan/dds/clock.h"
#include "swarmplan/traj/trajectory_msg.h"

namespace swarmplan::testing {

inline std::string loopbackConfigUri() {
  return std::string("file://") + SWARMPLAN_SOURCE_DIR + "/configs/dds/loopback.xml";
}

/// Points CYCLONEDDS_URI at configs/dds/loopback.xml (read when a domain is created) and returns
/// a domain id for this process: ctest runs every test in its own process, so parallel jobs get
/// different domains. Override with SWARMPLAN_DDS_TEST_DOMAIN (child processes do).
inline int useLoopbackDomain() {
  setenv("CYCLONEDDS_URI", loopbackConfigUri().c_str(), 1);
  if (const char* d = std::getenv("SWARMPLAN_DDS_TEST_DOMAIN")) return std::atoi(d);
  return 1 + static_cast<int>(getpid() % 229);
}

/// Polls `done` until it holds or timeout_s of wall time pass; true when it held.
template <class Done>
bool waitFor(Done&& done, double timeout_s) {
  const double deadline = dds::steadyClockS() + timeout_s;
  while (!done()) {
    if (dds::steadyClockS() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

/// A valid cubic trajectory message with `points` control points.
inline traj::TrajectoryMsg sampleMsg(int agent, std::uint64_t seq, traj::TrajectoryMsg::Kind kind,
                                     double stamp_s, int points = 100) {
  traj::TrajectoryMsg m;
  m.agent_id = agent;
  m.seq = seq;
  m.kind = kind;
  m.stamp_s = stamp_s;
  m.start_time_s = stamp_s + 0.5;
  m.dt_s = 0.15;
  m.degree = 3;
  m.radius_m = 0.25;
  for (int i = 0; i < points; ++i) {
    m.control_points.emplace_back(0.1 * i + agent, 0.01 * i * i - 2.5, 1.0 + 1e-3 * seq);
  }
  return m;
}

}  // namespace swarmplan::testing
