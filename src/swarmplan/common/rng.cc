#include "swarmplan/common/rng.h"

#include <cmath>
#include <numbers>

#include "swarmplan/common/check.h"

namespace swarmplan {

std::int64_t Rng::uniformInt(std::int64_t lo, std::int64_t hi) {
  SP_CHECK(lo <= hi, "empty range [{}, {}]", lo, hi);
  const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1ULL;
  if (span == 0) return static_cast<std::int64_t>(engine_());  // full 64-bit range
  const std::uint64_t limit = UINT64_MAX - (UINT64_MAX % span);
  std::uint64_t r = engine_();
  while (r >= limit) r = engine_();
  return lo + static_cast<std::int64_t>(r % span);
}

double Rng::normal(double mean, double stddev) {
  double u1 = uniform01();
  while (u1 <= 0.0) u1 = uniform01();
  const double u2 = uniform01();
  return mean + stddev * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace swarmplan
