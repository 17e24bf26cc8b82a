// The wait before the replan that follows a failed delay check (docs/design.md, section 2).
//
// A delay check that fails against a peer's committed trajectory or brake fails against
// something final: the next replan sees it and plans around it, so it starts at once. One that
// fails against a peer's `new` trajectory may be one of a pair: two drones whose publications lie
// within δ_DC - latency of each other each receive the other's new trajectory inside their own
// window, both fail, both replan at once, and in step (a simultaneous start, fixed compute) they
// fail together for ever. After such a failure the drone waits a seeded random time, uniform in
// [0, w) with w = δ_DC times 1, 2, 4, 4, ... for the 1st, 2nd, 3rd, ... such failure in a row, so
// the two publications drift apart and one of the checks passes. Waiting is safe: the committed
// trajectory is kept and ends at rest, and brakes and peer watching run on as before.
#pragma once

#include <algorithm>
#include <cstdint>

#include "swarmplan/common/rng.h"

namespace swarmplan::swarm {

class CheckBackoff {
 public:
  /// At most this many window lengths of waiting after one failure.
  static constexpr int kMaxWindows = 4;

  explicit CheckBackoff(std::uint64_t seed) : rng_(seed ^ 0xDC0FFB0FFULL) {}

  /// The wait, s, after a failed check of a window window_s long; `against_new`: it failed
  /// against a peer's `new` trajectory (else a committed one or a brake: 0, and the run of
  /// failures is not extended).
  double afterFailure(bool against_new, double window_s) {
    if (!against_new) return 0.0;
    in_row_ = std::min(in_row_ + 1, kMaxWindows);
    return rng_.uniform01() * std::min(1 << (in_row_ - 1), kMaxWindows) * window_s;
  }
  /// A check passed: the next failure waits one window at most again.
  void onPass() { in_row_ = 0; }
  /// Failures against new trajectories since the last pass.
  [[nodiscard]] int inRow() const { return in_row_; }

 private:
  Rng rng_;
  int in_row_ = 0;
};

}  // namespace swarmplan::swarm
