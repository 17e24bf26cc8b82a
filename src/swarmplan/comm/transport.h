// The one interface every transport implements (the simulated network's per-agent endpoint
// now, the DDS transport later): publish to all peers, poll what has arrived. Clock-free: the
// caller passes the current time (simulated or wall clock).
#pragma once

#include <vector>

#include "swarmplan/common/types.h"

namespace swarmplan::comm {

template <class Payload>
class Transport {
 public:
  virtual ~Transport() = default;

  /// Sends `payload` to every other agent, stamped with the sender's current time.
  virtual void publish(TimeS now_s, const Payload& payload) = 0;
  /// Every payload that has arrived by now_s and was not returned before, oldest first.
  virtual std::vector<Payload> poll(TimeS now_s) = 0;
};

}  // namespace swarmplan::comm
