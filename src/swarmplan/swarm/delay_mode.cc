#include "swarmplan/swarm/delay_mode.h"

namespace swarmplan::swarm {

std::string toString(DelayMode mode) {
  switch (mode) {
    case DelayMode::kNone:
      return "none";
    case DelayMode::kAll:
      return "all";
    case DelayMode::kCdd:
      return "cdd";
  }
  return "?";
}

std::string toString(DelayCheckRule rule) {
  return rule == DelayCheckRule::kPublication ? "publication" : "conflict";
}

}  // namespace swarmplan::swarm
