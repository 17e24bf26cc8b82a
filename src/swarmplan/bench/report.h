// Rebuilds a benchmark directory's report from the run directories on disk: DIR/results.csv,
// DIR/table.md and DIR/plots/*.png. Used after a benchmark and by `bench --aggregate-only`.
#pragma once

#include <string>
#include <vector>

namespace swarmplan::bench {

struct ReportFiles {
  int runs = 0;   ///< summary.json files aggregated
  int cells = 0;  ///< (scenario, delay, mode) cells
  std::string results_csv;
  std::string table_md;
  std::vector<std::string> plots;
};

/// Aggregates every DIR/runs/**/summary.json; `title` heads table.md. Throws std::runtime_error
/// when there is no run to aggregate or a file cannot be written.
ReportFiles writeReport(const std::string& out_dir, const std::string& title);

}  // namespace swarmplan::bench
