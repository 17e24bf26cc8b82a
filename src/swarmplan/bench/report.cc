#include "swarmplan/bench/report.h"

#include <fmt/format.h>

#include <filesystem>

#include "swarmplan/bench/aggregate.h"
#include "swarmplan/bench/plots.h"
#include "swarmplan/bench/results.h"

namespace swarmplan::bench {

ReportFiles writeReport(const std::string& out_dir, const std::string& title) {
  namespace fs = std::filesystem;
  const std::vector<RunRecord> records = collectRuns(out_dir);
  if (records.empty()) {
    throw std::runtime_error(
        fmt::format("no finished run under {}/runs (no summary.json found)", out_dir));
  }
  const std::vector<CellAggregate> cells = aggregate(records);
  ReportFiles f;
  f.runs = static_cast<int>(records.size());
  f.cells = static_cast<int>(cells.size());
  f.results_csv = (fs::path(out_dir) / "results.csv").string();
  f.table_md = (fs::path(out_dir) / "table.md").string();
  writeResultsCsv(f.results_csv, records);
  writeTableMd(f.table_md, title, cells, records, collectFailedRuns(out_dir));
  f.plots = writePlots((fs::path(out_dir) / "plots").string(), cells);
  return f;
}

}  // namespace swarmplan::bench
