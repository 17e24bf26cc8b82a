// Small order statistics used by timing reports and metrics.
#pragma once

#include <vector>

namespace swarmplan {

/// q-quantile (0..1) by linear interpolation between order statistics; 0 for an empty input.
double quantile(std::vector<double> values, double q);
inline double median(const std::vector<double>& values) { return quantile(values, 0.5); }

}  // namespace swarmplan
