// Giving way (docs/design.md, "Liveness"): the rule that replaces the right-hand detour.
//
// A peer is *waiting* when its trajectory rests (ends within waiting_m of where it is now) away
// from its goal: its replans found no way on. A drone *blocks* a waiting peer when it is within
// lane_m of the peer's way (the straight segment from the peer to its goal) or of its goal. A
// drone gives way to a waiting peer it blocks when the peer has priority: a drone parked at its
// goal gives way to every waiting peer, others to peers of lower id. Giving way means aiming at
// a point aside_m off the peer's way, on the side the drone is already on, for hold_s; then the
// rule is asked again, and without a peer to give way to the drone aims at its goal again. A
// drone never leaves its goal for any other reason.
//
// Pure function of what every drone knows: the peers' received trajectories and the mission's
// goals (AgentOptions::peer_goals, from the scenario every drone flies).
#pragma once

#include <map>
#include <optional>
#include <span>
#include <vector>

#include "swarmplan/common/params.h"
#include "swarmplan/common/types.h"
#include "swarmplan/swarm/peer_store.h"

namespace swarmplan::swarm {

struct GiveWayOptions {
  bool enabled = true;     ///< aim rule give_way (planner.aim): off never steps aside
  double near_m = 3.0;     ///< only peers this close are looked at
  double lane_m = 1.0;     ///< blocking: this close to a waiting peer's way or goal
  double aside_m = 1.6;    ///< a drone giving way aims this far off the peer's way
  double hold_s = 2.0;     ///< and keeps that aim this long before asking again
  double waiting_m = 0.3;  ///< waiting: the trajectory ends this close to where the peer is
};

/// The give_way_* keys of the scenario's agent section (on/off is planner.aim's give_way).
const ParamTable<GiveWayOptions>& giveWayParams();

/// What a drone knows about one peer at the time of a plan.
struct PeerIntent {
  int id = -1;
  Vec3 position = Vec3::Zero();    ///< on its trajectory now
  Vec3 rest_point = Vec3::Zero();  ///< where its trajectory ends
  Vec3 goal = Vec3::Zero();        ///< its mission goal
};

/// The drone asking.
struct GiveWayQuery {
  int id = -1;
  Vec3 position = Vec3::Zero();  ///< where its new trajectory starts
  Vec3 goal = Vec3::Zero();
  double goal_tolerance_m = 0.3;  ///< at the goal (parked) within this; peers arrived within it
  /// Where its committed trajectory comes to rest (nullopt: unknown, treated as waiting). A drone
  /// still on its way (resting farther than waiting_m from where it is) does not give way: it is
  /// leaving, or it will stop and be waiting itself.
  std::optional<Vec3> rest_point;
};

struct GiveWay {
  Vec3 aim = Vec3::Zero();  ///< the point to step aside to
  int peer_id = -1;         ///< the waiting peer given way to
};

/// True when the peer rests away from its goal (its replans find no way on).
[[nodiscard]] bool isWaiting(const PeerIntent& peer, double goal_tolerance_m,
                             const GiveWayOptions& options);

/// The step aside for the nearest waiting peer with priority that the drone blocks; nullopt
/// when there is none (or !options.enabled).
[[nodiscard]] std::optional<GiveWay> giveWay(const GiveWayQuery& me,
                                             std::span<const PeerIntent> peers,
                                             const GiveWayOptions& options);

/// What a drone knows of its peers at `now` for giving way: one intent per stored trajectory of
/// every peer with a known goal (AgentOptions::peer_goals).
[[nodiscard]] std::vector<PeerIntent> peerIntents(const PeerStore& peers,
                                                  const std::map<int, Vec3>& goals, TimeS now);

}  // namespace swarmplan::swarm
