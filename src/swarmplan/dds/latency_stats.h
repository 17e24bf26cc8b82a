// One-way latency statistics: count over the whole run, quantiles over the last `window`
// samples (bounded memory for long runs). Latency = receive time - sender stamp, meaningful when
// both come from one clock (the processes of one host, or hosts with synchronized clocks).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace swarmplan::dds {

struct LatencySummary {
  std::uint64_t count = 0;  ///< samples ever added
  double p50_s = 0.0;       ///< over the window; 0 when empty
  double p99_s = 0.0;
  double max_s = 0.0;  ///< over the whole run
};

class LatencyStats {
 public:
  explicit LatencyStats(std::size_t window = 4096);

  void add(double latency_s);
  [[nodiscard]] LatencySummary summary() const;
  [[nodiscard]] std::uint64_t count() const { return count_; }

 private:
  std::size_t window_;
  std::vector<double> ring_;
  std::size_t next_ = 0;
  std::uint64_t count_ = 0;
  double max_s_ = 0.0;
};

}  // namespace swarmplan::dds
