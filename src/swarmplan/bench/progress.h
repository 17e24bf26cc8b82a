// Progress of a benchmark on stderr: a redrawn bar with ETA on a terminal, one plain line per
// finished run otherwise ("[37/900] table1 cdd 50ms trial 12: ok (3.1 s)").
#pragma once

#include <cstdio>
#include <string>

namespace swarmplan::bench {

class ProgressReporter {
 public:
  /// `total` runs in the grid, `already_done` of them skipped; `bar` redraws one line in place.
  ProgressReporter(std::FILE* out, int total, int already_done, bool bar);

  /// One run finished (this session) after `wall_s` seconds; `label` names it, `status` is "ok",
  /// "collision" or "FAILED: reason".
  void finished(const std::string& label, const std::string& status, double wall_s);
  /// Ends the bar line (no-op for plain lines).
  void close();

 private:
  void drawBar(const std::string& last);

  std::FILE* out_;
  int total_;
  int done_;
  int done_this_session_ = 0;
  bool bar_;
  double start_s_;
};

/// "1h02m", "3m05s", "12s".
std::string formatDuration(double seconds);

}  // namespace swarmplan::bench
