// What one drone knows of the others: for every peer its committed trajectory and the `new` one
// under its delay check, side by side (RMADER). A committed message replaces all of that peer's
// entries. Every received message passes the validator of message_check.h first (roster, shape,
// finiteness, map bounds, dynamic limits, stamp and start windows, a token bucket per sender,
// order by (stamp, seq) with a bounded sequence jump); a message that fails is rejected, counted
// by reason and changes nothing.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "swarmplan/common/types.h"
#include "swarmplan/swarm/message_check.h"
#include "swarmplan/traj/peer_trajectory.h"
#include "swarmplan/traj/trajectory_msg.h"

namespace swarmplan::swarm {

struct PeerStoreOptions {
  MessageCheckOptions check;  ///< the validator (message_check.h)
  double new_ttl_s = 2.0;     ///< a `new` entry with no commit after this long is dropped
};

struct PeerEntry {
  traj::TrajectoryMsg msg;
  traj::UniformBspline traj;
  TimeS received_s = 0.0;
};

/// What insertion did with one message.
struct InsertResult {
  MessageVerdict verdict = MessageVerdict::kAccepted;
  /// The message passed checkMessage (the stateless part): its stamp is plausible, so its
  /// latency may be measured, even when the order or the rate limit then rejected it.
  bool plausible = false;
  /// Accepted, and a committed trajectory equal from now on to the stored committed one of that
  /// peer (a re-publication): it carries no new information for the delay check.
  bool unchanged = false;
  [[nodiscard]] bool accepted() const { return verdict == MessageVerdict::kAccepted; }
};

class PeerStore {
 public:
  PeerStore(int own_id, PeerStoreOptions options);

  /// Validates and stores a message received at `now` (rejections are counted).
  InsertResult accept(const traj::TrajectoryMsg& msg, TimeS now);
  /// accept(); nullopt when accepted, else the verdict's name.
  std::optional<std::string> insert(const traj::TrajectoryMsg& msg, TimeS now);
  /// Drops `new` entries older than new_ttl_s.
  void expire(TimeS now);

  /// Every stored trajectory (committed and new) of every peer, for planning and checks.
  [[nodiscard]] std::vector<traj::PeerTrajectory> trajectories() const;
  /// The stored entries of one peer (empty when unknown).
  [[nodiscard]] std::vector<const PeerEntry*> entries(int peer_id) const;
  [[nodiscard]] std::vector<int> peerIds() const;
  [[nodiscard]] int accepted() const { return accepted_; }
  [[nodiscard]] int rejected() const { return rejected_; }
  /// Accepted re-publications of an unchanged committed trajectory.
  [[nodiscard]] int unchanged() const { return unchanged_; }
  /// Rejection counts by MessageVerdict name ("not_in_roster", "stale", ...).
  [[nodiscard]] const std::map<std::string, int>& rejectedByReason() const { return by_reason_; }
  [[nodiscard]] const PeerStoreOptions& options() const { return options_; }

 private:
  struct Peer {
    std::optional<PeerEntry> committed;
    std::optional<PeerEntry> pending_new;
    SenderRecord sender;
  };
  InsertResult reject(MessageVerdict verdict, bool plausible);

  int own_id_;
  PeerStoreOptions options_;
  std::map<int, Peer> peers_;
  int accepted_ = 0;
  int rejected_ = 0;
  int unchanged_ = 0;
  std::map<std::string, int> by_reason_;
};

/// True when b equals a from time t on: same knot span and degree, knots aligned, and the
/// control points that shape [t, end] equal (so the two splines agree at every time >= t).
bool sameFrom(const traj::UniformBspline& a, const traj::UniformBspline& b, TimeS t);

}  // namespace swarmplan::swarm
