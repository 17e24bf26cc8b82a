#include "swarmplan/swarm/latency_monitor.h"

#include <algorithm>
#include <cmath>

#include "swarmplan/common/check.h"
#include "swarmplan/common/stats.h"

namespace swarmplan::swarm {

LatencyMonitor::LatencyMonitor(AdaptiveDelayOptions options, double configured_window_s)
    : options_(options), configured_s_(configured_window_s) {
  SP_CHECK(options_.samples >= 1, "latency window must hold >= 1 sample");
  SP_CHECK(options_.quantile > 0.0 && options_.quantile <= 1.0, "quantile {} not in (0, 1]",
           options_.quantile);
  ring_.reserve(options_.samples);
}

void LatencyMonitor::add(double latency_s) {
  if (!std::isfinite(latency_s)) return;
  if (latency_s < 0.0) {
    ++negative_;
    latency_s = 0.0;
  }
  if (ring_.size() < options_.samples) {
    ring_.push_back(latency_s);
  } else {
    ring_[next_] = latency_s;
    next_ = (next_ + 1) % options_.samples;
  }
  ++count_;
  dirty_ = true;
}

double LatencyMonitor::quantileS(double q) const { return quantile(ring_, q); }

double LatencyMonitor::windowS() const {
  if (!options_.enabled || ring_.empty()) return configured_s_;
  if (dirty_) {
    const double q = quantileS(options_.quantile);
    window_s_ = configured_s_;
    if (q + options_.trigger_margin_s > configured_s_) {
      window_s_ = std::max(configured_s_, std::min(options_.max_window_s, q + options_.margin_s));
    }
    dirty_ = false;
  }
  return window_s_;
}

}  // namespace swarmplan::swarm
