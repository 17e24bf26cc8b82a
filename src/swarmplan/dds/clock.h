// The clocks a DDS runtime reads (the rest of the layer takes time as a parameter).
#pragma once

#include "swarmplan/common/types.h"

namespace swarmplan::dds {

/// CLOCK_REALTIME in seconds since the epoch: stamp messages with it when latency is measured
/// across hosts (needs synchronized clocks, e.g. NTP or PTP).
[[nodiscard]] TimeS wallClockS();
/// CLOCK_MONOTONIC in seconds: shared by every process of one host, never jumps; use it for
/// timeouts and for stamps when all drones run on one host.
[[nodiscard]] TimeS steadyClockS();
/// CLOCK_THREAD_CPUTIME_ID in seconds: the CPU time of the calling thread (statistics).
[[nodiscard]] double threadCpuS();

}  // namespace swarmplan::dds
