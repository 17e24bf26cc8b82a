#include "swarmplan/dds/clock.h"

#include <time.h>

namespace swarmplan::dds {
namespace {

TimeS readClock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

TimeS wallClockS() { return readClock(CLOCK_REALTIME); }
TimeS steadyClockS() { return readClock(CLOCK_MONOTONIC); }
double threadCpuS() { return readClock(CLOCK_THREAD_CPUTIME_ID); }

}  // namespace swarmplan::dds
