// What one drone knows of the others: for every peer its committed trajectory and the `new` one
// under its delay check, side by side (RMADER). A committed message replaces all of that peer's
// entries. Every received message is validated first; a message that fails (NaN/Inf, wrong
// degree, too many points, a stamp far in the future, the drone's own id, an old sequence
// number) is rejected and counted and changes nothing.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "swarmplan/common/types.h"
#include "swarmplan/traj/peer_trajectory.h"
#include "swarmplan/traj/trajectory_msg.h"

namespace swarmplan::swarm {

struct PeerStoreOptions {
  traj::TrajectoryMsgLimits limits;
  double max_future_stamp_s = 1.0;  ///< reject stamps more than this ahead of the receive time
  double max_agent_id = 100000;     ///< ids outside [0, max] are impossible
  double new_ttl_s = 2.0;           ///< a `new` entry with no commit after this long is dropped
};

struct PeerEntry {
  traj::TrajectoryMsg msg;
  traj::UniformBspline traj;
  TimeS received_s = 0.0;
};

class PeerStore {
 public:
  PeerStore(int own_id, PeerStoreOptions options);

  /// Validates and stores a message received at `now`. Returns nullopt when accepted, else the
  /// reason it was rejected (also counted in rejected()).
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
  /// Rejection counts by reason category ("invalid", "own_id", "future_stamp", "stale", "bad_id").
  [[nodiscard]] const std::map<std::string, int>& rejectedByReason() const { return by_reason_; }

 private:
  struct Peer {
    std::optional<PeerEntry> committed;
    std::optional<PeerEntry> pending_new;
    std::uint64_t last_seq = 0;
    bool has_seq = false;
  };
  std::optional<std::string> reject(const std::string& category, std::string reason);

  int own_id_;
  PeerStoreOptions options_;
  std::map<int, Peer> peers_;
  int accepted_ = 0;
  int rejected_ = 0;
  std::map<std::string, int> by_reason_;
};

}  // namespace swarmplan::swarm
