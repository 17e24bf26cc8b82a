// What a drone flown by PX4 assumes of a peer whose agent died (docs/px4.md, "A dead agent"):
// PX4 keeps tracking the last setpoint it got, i.e. the peer's position when its agent died,
// and after COM_OF_LOSS_T its offboard-loss failsafe (COM_OBL_RC_ACT = 5, hold, as the launcher
// sets it) holds it there. So a lost peer is not taken to fly on along its last committed
// trajectory (the simulated vehicle's assumption) but to hover where it was last heard: the
// planning thread hands the Agent a stop there, as a `brake` of that peer (executed, re-checked
// at once with priority, held by the PeerStore for good), its radius widened by a margin for
// the drift of PX4's hold. Clock-free.
#pragma once

#include <map>
#include <optional>

#include "swarmplan/common/types.h"
#include "swarmplan/traj/trajectory_msg.h"

namespace swarmplan::runtime {

class LostPeerHolds {
 public:
  /// default_radius_m: of a peer lost before any trajectory of it was heard (e.g. its PX4
  /// failed on the way to its start).
  LostPeerHolds(double hold_margin_m, double default_radius_m)
      : margin_m_(hold_margin_m), default_radius_m_(default_radius_m) {}

  /// A peer's trajectory message as received (its sequence number and radius).
  void onTrajectory(const traj::TrajectoryMsg& m);
  /// A peer's state as received.
  void onState(int peer, const Vec3& position);
  /// The stop of `peer` at its last heard position, from now_s on; nothing when no state of it
  /// was heard.
  [[nodiscard]] std::optional<traj::TrajectoryMsg> holdFor(int peer, double now_s) const;

 private:
  struct Peer {
    std::uint64_t seq = 0;
    double radius_m = 0.0;
    std::optional<Vec3> position;
  };
  double margin_m_;
  double default_radius_m_;
  std::map<int, Peer> peers_;
};

}  // namespace swarmplan::runtime
