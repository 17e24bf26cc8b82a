// How a drone guards its new trajectories against communication delay (docs/design.md, "Delay
// Check"). The enums name the variants; swarm/delay_check.h implements them.
#pragma once

#include <array>
#include <string>

#include "swarmplan/common/enum_names.h"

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

namespace swarmplan {
template <>
struct EnumNames<swarm::DelayMode> {
  static constexpr std::array table{NamedValue{swarm::DelayMode::kNone, "none"},
                                    NamedValue{swarm::DelayMode::kAll, "all"},
                                    NamedValue{swarm::DelayMode::kCdd, "cdd"}};
};
template <>
struct EnumNames<swarm::DelayCheckRule> {
  static constexpr std::array table{NamedValue{swarm::DelayCheckRule::kPublication, "publication"},
                                    NamedValue{swarm::DelayCheckRule::kConflict, "conflict"}};
};
}  // namespace swarmplan
