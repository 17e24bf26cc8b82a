// A drone's word checked against what it does (docs/design.md, "A drone that lies"): what one
// drone holds against each peer, and whether a peer keeps it from its own goal.
//
// A peer is *flagged*, for good and counted once, when
// - its published states disagree with its committed trajectory: a state farther than
//   state_bound_m from where the trajectory held then put it at the state's stamp adds 1 to its
//   score, one within takes 0.25 off (not below 0), and the score reaching disagreements flags
//   it (an honest drone is within its tracking bound; two writers taking turns disagree half
//   the time and still get there);
// - it rests within hold_radius_m of another drone's mission goal for goal_hold_s (a parked
//   drone rests at its own goal; a waiting one moves on or gives way within seconds);
// - the transport saw two writers claim its identity, taking turns (onTwoWriters: a second
//   process with its credentials, or anyone on an unsecured domain).
// A flagged peer's trajectories are still avoided (nobody can tell which of two claims is true:
// safety first), but it is never the last word on liveness: the give-way rule does not step
// aside for it, and when it keeps this drone from its goal the flight says so (goalBlocked()).
//
// This drone's goal is *blocked* by a flagged peer, or one parked at its own goal, whose committed
// trajectory rests within the CHECK's separation of the goal: then no plan can end there (a peer
// resting on its way, e.g. at its start in a jam, is left to the liveness mechanisms).
// goalBlocked() tells by whom and since when
// (gaps shorter than clear_s do not end it: two writers taking turns at the peer's id alternate
// the trajectory held); the runtimes report it, and the DDS agent ends its flight as blocked
// after blocked_after_s (exit 4).
//
// Clock-free and transport-free, like the Agent that holds it.
#pragma once

#include <map>
#include <optional>
#include <vector>

#include "swarmplan/common/enum_names.h"
#include "swarmplan/common/params.h"
#include "swarmplan/common/types.h"
#include "swarmplan/swarm/peer_store.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::swarm {

struct PeerAuditOptions {
  /// A state farther than this from the peer's committed trajectory at its stamp disagrees (the
  /// peer's tracking bound, its state's age, a margin).
  double state_bound_m = 2.0;
  int disagreements = 25;  ///< the score (disagreeing states, net) that flags the peer
  double goal_hold_s = 20.0;     ///< resting on another drone's goal this long flags the peer
  double hold_radius_m = 0.5;    ///< "on" a goal: its trajectory rests this close to it
  /// The DDS agent ends a flight whose goal was blocked by one peer this long (exit 4).
  double blocked_after_s = 30.0;
  double clear_s = 2.0;  ///< a goal clear this long is no longer blocked
};

/// The audit_* and blocked_after_s keys of the scenario's agent section.
const ParamTable<PeerAuditOptions>& peerAuditParams();

enum class PeerFlagReason { kDisagrees, kHoldsAGoal, kTwoWriters };

struct PeerFlag {
  int id = -1;
  PeerFlagReason reason = PeerFlagReason::kDisagrees;
  TimeS since_s = 0.0;
};

/// A peer whose committed trajectory rests on this drone's goal, since since_s (last seen there
/// at seen_s).
struct GoalBlock {
  int id = -1;
  TimeS since_s = 0.0;
  TimeS seen_s = 0.0;
};

class PeerAudit {
 public:
  /// `goals`: every drone's mission goal by id (this one's included); `separation_m`: the
  /// CHECK's centre distance (blocking: a peer resting closer than it to this drone's goal).
  PeerAudit(int own_id, PeerAuditOptions options, std::map<int, Vec3> goals, double separation_m);

  /// A state of peer `id`: at `stamp_s` it was at `position`. `committed`: the peer's committed
  /// trajectory held now (nullptr: none, nothing to compare).
  void onState(int id, TimeS stamp_s, const Vec3& position, const traj::UniformBspline* committed,
               TimeS now);
  /// The transport saw two writers claim peer `id`'s identity.
  void onTwoWriters(int id, TimeS now);
  /// The goal watches at `now`, from the committed trajectories `peers` holds.
  void update(const PeerStore& peers, TimeS now);

  [[nodiscard]] bool flagged(int id) const { return flagged_.count(id) != 0; }
  /// Every flag, in the order raised.
  [[nodiscard]] const std::vector<PeerFlag>& flags() const { return flags_; }
  [[nodiscard]] std::optional<GoalBlock> goalBlocked() const { return block_; }
  [[nodiscard]] const PeerAuditOptions& options() const { return options_; }

 private:
  void flag(int id, PeerFlagReason reason, TimeS now);

  int own_id_;
  PeerAuditOptions options_;
  std::map<int, Vec3> goals_;
  double separation_m_;
  std::map<int, double> disagreeing_;  // the disagreement score, by peer
  std::map<int, TimeS> resting_on_;  // since when a peer rests on another drone's goal
  std::map<int, PeerFlagReason> flagged_;
  std::vector<PeerFlag> flags_;
  std::optional<GoalBlock> block_;
};

}  // namespace swarmplan::swarm

namespace swarmplan {
template <>
struct EnumNames<swarm::PeerFlagReason> {
  static constexpr std::array table{
      NamedValue{swarm::PeerFlagReason::kDisagrees, "states_disagree"},
      NamedValue{swarm::PeerFlagReason::kHoldsAGoal, "holds_a_goal"},
      NamedValue{swarm::PeerFlagReason::kTwoWriters, "two_writers"}};
};
}  // namespace swarmplan
