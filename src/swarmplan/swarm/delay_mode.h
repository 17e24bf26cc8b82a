// How a drone guards its new trajectories against communication delay (DESIGN.md §3).
#pragma once

#include <string>

namespace swarmplan::swarm {

enum class DelayMode {
  kNone,  ///< EGO-Swarm-like: no delay check, one-step publication
  kAll,   ///< RMADER-like: every peer is delay-checked
  kCdd,   ///< the paper: only peers in the Communication Delay Danger set (Alg. 2)
};

/// What fails a delay check.
enum class DelayCheckRule {
  kPublication,  ///< any publication by a checked peer during the window (the paper's wording)
  kConflict,     ///< a real conflict with a trajectory received in the window (RMADER)
};

std::string toString(DelayMode mode);
std::string toString(DelayCheckRule rule);

}  // namespace swarmplan::swarm
