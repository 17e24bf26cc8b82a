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

/// Which peers the cdd mode watches (issue 15; docs/design.md, "Delay Check").
enum class DangerSet {
  kEndpoints,  ///< Alg. 2: the trajectories' end points closer than 2 x_max (x_max = v_max t_max)
  kSwept,      ///< the received trajectory comes within separation + v_max δ_DC of the own one
};

std::string toString(DelayMode mode);
std::string toString(DelayCheckRule rule);
std::string toString(DangerSet set);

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
template <>
struct EnumNames<swarm::DangerSet> {
  static constexpr std::array table{NamedValue{swarm::DangerSet::kEndpoints, "endpoints"},
                                    NamedValue{swarm::DangerSet::kSwept, "swept"}};
};
}  // namespace swarmplan
