// Delay injection for experiments: holds each received item for fixed_s + U[0, jitter_s) (seeded)
// after its receive time before it is released. Per sender FIFO, like a reliable DDS writer: an
// item is never released before an earlier item of the same sender. Clock-free. With the default
// options (no delay) an item is released at its receive time.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "swarmplan/common/check.h"
#include "swarmplan/common/rng.h"
#include "swarmplan/common/types.h"

namespace swarmplan::dds {

struct DelayOptions {
  double fixed_s = 0.0;   ///< added to every item, seconds (>= 0)
  double jitter_s = 0.0;  ///< plus uniform [0, jitter_s), seconds (>= 0)
  std::uint64_t seed = 1;

  void validate() const {
    SP_CHECK(std::isfinite(fixed_s) && fixed_s >= 0.0, "delay fixed_s must be >= 0, got {}",
             fixed_s);
    SP_CHECK(std::isfinite(jitter_s) && jitter_s >= 0.0, "delay jitter_s must be >= 0, got {}",
             jitter_s);
  }
  [[nodiscard]] bool enabled() const { return fixed_s > 0.0 || jitter_s > 0.0; }
};

template <class T>
class DelayQueue {
 public:
  explicit DelayQueue(const DelayOptions& options = {}) : options_(options), rng_(options.seed) {
    options_.validate();
  }

  /// Queues `item` of `sender` received at received_s.
  void push(int sender, TimeS received_s, T item) {
    TimeS release = received_s + options_.fixed_s;
    if (options_.jitter_s > 0.0) release += rng_.uniform(0.0, options_.jitter_s);
    auto [it, inserted] = last_release_s_.emplace(sender, release);
    if (!inserted) it->second = release = std::max(release, it->second);
    heap_.push_back(Held{release, next_order_++, std::move(item)});
    std::push_heap(heap_.begin(), heap_.end(), Later{});
  }

  /// Items released at or before now_s, by (release time, push order).
  std::vector<T> popDue(TimeS now_s) {
    std::vector<T> out;
    while (!heap_.empty() && heap_.front().release_s <= now_s) {
      std::pop_heap(heap_.begin(), heap_.end(), Later{});
      out.push_back(std::move(heap_.back().item));
      heap_.pop_back();
    }
    return out;
  }

  /// Release time of the next held item, if any (for event loops).
  [[nodiscard]] std::optional<TimeS> nextReleaseS() const {
    if (heap_.empty()) return std::nullopt;
    return heap_.front().release_s;
  }
  [[nodiscard]] std::size_t size() const { return heap_.size(); }
  [[nodiscard]] const DelayOptions& options() const { return options_; }

 private:
  struct Held {
    TimeS release_s;
    std::uint64_t order;
    T item;
  };
  struct Later {
    bool operator()(const Held& a, const Held& b) const {
      if (a.release_s != b.release_s) return a.release_s > b.release_s;
      return a.order > b.order;
    }
  };

  DelayOptions options_;
  Rng rng_;
  std::vector<Held> heap_;
  std::map<int, TimeS> last_release_s_;
  std::uint64_t next_order_ = 0;
};

}  // namespace swarmplan::dds
