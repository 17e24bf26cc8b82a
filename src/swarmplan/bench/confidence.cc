#include "swarmplan/bench/confidence.h"

#include <array>
#include <cmath>

#include "swarmplan/common/check.h"

namespace swarmplan::bench {

Interval wilsonInterval(int successes, int n, double z) {
  SP_CHECK(n >= 0 && successes >= 0 && successes <= n, "successes {} of n {}", successes, n);
  if (n == 0) return {0.0, 0.0, 1.0};
  const double nn = n;
  const double p = successes / nn;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double center = (p + z2 / (2.0 * nn)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  return {p, std::max(0.0, center - half), std::min(1.0, center + half)};
}

double studentT975(int dof) {
  SP_CHECK(dof >= 1, "degrees of freedom {}", dof);
  static constexpr std::array<double, 30> kTable = {
      12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
      2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
      2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  if (dof <= 30) return kTable[static_cast<std::size_t>(dof - 1)];
  // Cornish-Fisher expansion of t in terms of the normal quantile z (Abramowitz & Stegun 26.7.5).
  const double z = 1.959963984540054;
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  const double v = dof;
  return z + (z3 + z) / (4 * v) + (5 * z5 + 16 * z3 + 3 * z) / (96 * v * v) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * v * v * v);
}

Interval meanInterval(const std::vector<double>& values) {
  if (values.empty()) return {};
  const double n = static_cast<double>(values.size());
  double sum = 0.0;
  for (double v : values) sum += v;
  const double mean = sum / n;
  if (values.size() == 1) return {mean, mean, mean};
  double ss = 0.0;
  for (double v : values) ss += (v - mean) * (v - mean);
  const double sd = std::sqrt(ss / (n - 1.0));
  const double half = studentT975(static_cast<int>(values.size()) - 1) * sd / std::sqrt(n);
  return {mean, mean - half, mean + half};
}

}  // namespace swarmplan::bench
