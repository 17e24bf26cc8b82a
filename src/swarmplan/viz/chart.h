// Small PNG charts (Cairo) for benchmark reports: line charts with optional error bars, and box
// plots. Both draw axes with "nice" ticks, axis labels, a title and a legend.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "swarmplan/viz/top_view.h"

namespace swarmplan::viz {

struct ChartOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width_px = 800;
  int height_px = 500;
  std::optional<double> y_min;  ///< fixed y range (default: fitted to the data, from 0 if >= 0)
  std::optional<double> y_max;
};

/// One line: points (x[i], y[i]); when lo/hi are set (same size) a vertical error bar per point.
struct Series {
  std::string label;
  Rgb color;
  std::vector<double> x, y, lo, hi;
};

/// One box: whiskers at min/max, box from q1 to q3, a line at the median.
struct Box {
  std::string label;  ///< category under the box
  std::string group;  ///< legend entry (boxes of one group share a colour); empty: the label
  Rgb color;
  double min = 0, q1 = 0, median = 0, q3 = 0, max = 0;
  int n = 0;  ///< sample count, printed above the box
};

/// Five-number summary of `values` (quantiles by linear interpolation); empty -> zeros.
Box boxOf(const std::string& label, const std::string& group, Rgb color,
          const std::vector<double>& values);

/// About `target` round tick values (1, 2, 5 x 10^k steps) covering [lo, hi].
std::vector<double> niceTicks(double lo, double hi, int target = 6);

/// Writes a line chart; throws std::runtime_error when the PNG cannot be written and UsageError
/// when a series' vectors differ in size.
void saveLineChart(const std::string& png_path, const ChartOptions& options,
                   const std::vector<Series>& series);

/// Writes a box plot, boxes left to right in order; same errors as saveLineChart.
void saveBoxPlot(const std::string& png_path, const ChartOptions& options,
                 const std::vector<Box>& boxes);

}  // namespace swarmplan::viz
