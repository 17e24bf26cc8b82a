// The benchmark's PNG plots, one set per scenario in DIR/plots/: collision-free rate, stops and
// travel time against delay (one line per mode, 95% intervals as error bars) and the
// distribution of per-run replan compute medians (box per mode and delay).
#pragma once

#include <string>
#include <vector>

#include "swarmplan/bench/aggregate.h"

namespace swarmplan::bench {

/// Writes the plots into `plot_dir` (created) and returns the files written.
std::vector<std::string> writePlots(const std::string& plot_dir,
                                    const std::vector<CellAggregate>& cells);

}  // namespace swarmplan::bench
