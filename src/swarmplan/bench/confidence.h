// 95% confidence intervals for benchmark aggregates: Wilson score interval for a success rate and
// Student-t interval for a mean.
#pragma once

#include <vector>

namespace swarmplan::bench {

struct Interval {
  double estimate = 0.0;  ///< point estimate (rate or mean)
  double lo = 0.0;        ///< lower bound
  double hi = 0.0;        ///< upper bound
};

/// Wilson score interval for `successes` out of `n` trials at normal quantile z (1.96: 95%).
/// n = 0 gives {0, 0, 1}. Throws UsageError when successes > n or a count is negative.
Interval wilsonInterval(int successes, int n, double z = 1.96);

/// Two-sided 97.5% quantile of Student's t with `dof` degrees of freedom (the 95% interval's
/// multiplier): exact table for 1..30, Cornish-Fisher expansion beyond (error < 1e-4).
double studentT975(int dof);

/// mean ± t_{0.975, n-1} s / sqrt(n) with the sample standard deviation s. One value: the
/// interval collapses to the value; empty input: all zeros.
Interval meanInterval(const std::vector<double>& values);

}  // namespace swarmplan::bench
