// The latency-aware delay check (docs/design.md, "Latency-aware delay check"): every received
// message's latency (receive time - sender stamp) goes into a sliding window; the delay check
// window δ_DC the drone uses is the configured one, raised to a high quantile of the observed
// latency plus a margin when the configured one leaves less than trigger_margin_s above that
// quantile, bounded above by max_window_s. The window never falls below the configured one.
// Clock-free: latencies are computed by the caller from its own time and the message stamps.
#pragma once

#include <cstddef>
#include "swarmplan/common/params.h"
#include <vector>

namespace swarmplan::swarm {

struct AdaptiveDelayOptions {
  bool enabled = true;     ///< off: δ_DC stays the configured value (latency still measured)
  double quantile = 0.99;  ///< of the latency window
  double margin_s = 0.05;  ///< δ_DC = quantile + this, when raised
  double trigger_margin_s = 0.02;  ///< raise when the configured δ_DC < quantile + this
  double max_window_s = 1.0;       ///< upper bound of the raised δ_DC
  std::size_t samples = 256;       ///< sliding window of latencies
};

/// The adaptive_* keys of the scenario's delay_check section.
const ParamTable<AdaptiveDelayOptions>& adaptiveDelayParams();

class LatencyMonitor {
 public:
  LatencyMonitor(AdaptiveDelayOptions options, double configured_window_s);

  /// Records one latency, seconds; a negative one (clock offset) is clamped to 0 and counted.
  void add(double latency_s);
  /// The window to use now: the configured one, or raised (see file comment).
  [[nodiscard]] double windowS() const;
  /// q-quantile of the latencies in the sliding window (0 when empty).
  [[nodiscard]] double quantileS(double q) const;
  [[nodiscard]] std::size_t count() const { return count_; }
  [[nodiscard]] std::size_t negative() const { return negative_; }
  [[nodiscard]] double configuredS() const { return configured_s_; }
  [[nodiscard]] const AdaptiveDelayOptions& options() const { return options_; }

 private:
  AdaptiveDelayOptions options_;
  double configured_s_;
  std::vector<double> ring_;
  std::size_t next_ = 0;
  std::size_t count_ = 0;
  std::size_t negative_ = 0;
  mutable bool dirty_ = true;
  mutable double window_s_ = 0.0;
};

}  // namespace swarmplan::swarm
