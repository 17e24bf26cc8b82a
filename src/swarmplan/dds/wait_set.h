// A DDS wait set: blocks the calling thread until an attached condition triggers (e.g. a
// Reader's readCondition()) or a timeout passes. Setup throws DdsError.
#pragma once

#include <dds/dds.h>

#include "swarmplan/dds/entity.h"
#include "swarmplan/dds/participant.h"

namespace swarmplan::dds {

class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);

  /// Attaches a condition or entity; it must outlive its attachment (or be deleted first).
  void attach(dds_entity_t condition);
  /// True when some attached condition triggered within timeout_s (>= 0), false on timeout.
  bool wait(double timeout_s) const;

 private:
  Entity waitset_;
};

}  // namespace swarmplan::dds
