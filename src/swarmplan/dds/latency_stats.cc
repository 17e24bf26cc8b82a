#include "swarmplan/dds/latency_stats.h"

#include <algorithm>
#include <cmath>

#include "swarmplan/common/check.h"
#include "swarmplan/common/stats.h"

namespace swarmplan::dds {

LatencyStats::LatencyStats(std::size_t window) : window_(window) {
  SP_CHECK(window >= 1, "latency window must be >= 1, got {}", window);
  ring_.reserve(std::min<std::size_t>(window_, 1024));
}

void LatencyStats::add(double latency_s) {
  if (!std::isfinite(latency_s)) return;
  if (ring_.size() < window_) {
    ring_.push_back(latency_s);
  } else {
    ring_[next_] = latency_s;
    next_ = (next_ + 1) % window_;
  }
  max_s_ = count_ == 0 ? latency_s : std::max(max_s_, latency_s);
  ++count_;
}

LatencySummary LatencyStats::summary() const {
  LatencySummary s;
  s.count = count_;
  s.p50_s = quantile(ring_, 0.5);
  s.p99_s = quantile(ring_, 0.99);
  s.max_s = max_s_;
  return s;
}

}  // namespace swarmplan::dds
