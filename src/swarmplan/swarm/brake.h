// The emergency brake (docs/design.md, "The emergency brake") as free functions of the committed
// trajectory and the peer trajectories held, the way give_way.h is done: the stop along the
// committed trajectory, the choice among stops for clearance from the peers, and the two
// decisions that brake (the drone's own sensing: brakeForUnsafe; an executed peer trajectory:
// firstPeerCollision, then brakeForPeer). The Agent commits what they return.
//
// A stop keeps the committed trajectory up to a knot and then follows its control polygon,
// slowing down by a fixed deceleration per knot span, to rest: it stays close to the path the
// drone's map found clear. Among later starts and a gentler deceleration, chooseBrake takes the
// stop with the largest clearance from the peers that still rests where the committed trajectory
// is known safe.
#pragma once

#include <functional>
#include <optional>

#include "swarmplan/common/types.h"
#include "swarmplan/swarm/peer_store.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::swarm {

struct BrakeOptions {
  double decel_mps2 = 4.0;    ///< deceleration of the plain stop (AgentOptions::brake_decel_mps2)
  double reaction_s = 0.1;    ///< brake when the unsafe time is within the stop time plus this
  double separation_m = 0.5;  ///< a stop this clear of every peer (+ 0.1 m) is clear enough
  double radius_m = 0.2;      ///< the drone's radius: collisions at the radii sum ...
  double margin_m = 0.05;     ///< ... plus this (AgentOptions::brake_margin_m)
};

/// Extra distance kept from peer `id` in every peer test of this file: the Agent passes its clock
/// widening, v_max times that peer's residual clock disagreement (Agent::clockWidenM), so the
/// brake's collide distance and clearances are widened the way the delay check and the planner's
/// CHECK are (docs/design.md section 4, "Clocks that disagree"). Empty: none.
using PeerWidening = std::function<double(int id)>;

/// The committed trajectory unchanged up to the first knot after `now` plus `later_knots`, then
/// a stop along its control polygon, the control-point speed falling by decel_mps2 · dt per knot
/// span, ending at rest. On the committed trajectory's knot grid (cubic only).
[[nodiscard]] traj::UniformBspline brakeTrajectory(const traj::UniformBspline& committed, TimeS now,
                                                   double decel_mps2, int later_knots = 0);

/// Smallest distance from `b` to any peer trajectory held from `now` on, each less that peer's
/// widening (+inf: none near). Peers that cannot come within separation_m + 0.1 m (+ their
/// widening) of b's hull are skipped.
[[nodiscard]] double peerClearance(const traj::UniformBspline& b, const PeerStore& peers, TimeS now,
                                   double separation_m, const PeerWidening& widen = {});

struct BrakeChoice {
  traj::UniformBspline trajectory;  ///< the stop to commit
  double clearance_m = 0.0;         ///< its peerClearance
};

/// The emergency stop at `now` when the committed trajectory is known safe only until
/// `safe_until`: among brakeTrajectory(committed, now, a, k) for later starts k and a in
/// {decel, decel / 2} whose path to rest is no longer than the committed one's up to
/// safe_until, the one with the largest clearance (capped at separation_m + 0.1 m) from every
/// peer trajectory held; the plain brakeTrajectory(committed, now, decel) when it is already
/// clear or nothing else fits.
[[nodiscard]] BrakeChoice chooseBrake(const traj::UniformBspline& committed, const PeerStore& peers,
                                      TimeS now, TimeS safe_until, const BrakeOptions& options,
                                      const PeerWidening& widen = {});

/// The drone's sensing found the committed trajectory unsafe from t_unsafe on: the stop to
/// commit when the plain one would not come to rest before t_unsafe - reaction_s (chosen for a
/// safe stretch up to then), nullopt when a replan has time or the committed trajectory already
/// stops as fast.
[[nodiscard]] std::optional<BrakeChoice> brakeForUnsafe(const traj::UniformBspline& committed,
                                                        const PeerStore& peers, TimeS now,
                                                        TimeS t_unsafe,
                                                        const BrakeOptions& options,
                                                        const PeerWidening& widen = {});

/// The first time from `now` on that the committed trajectory comes within the radii sum plus
/// margin_m plus the peer's widening of an executed (committed or brake) peer trajectory held;
/// nullopt: never. Peers whose control-point boxes never come near the committed one's hull are
/// skipped.
[[nodiscard]] std::optional<TimeS> firstPeerCollision(const traj::UniformBspline& committed,
                                                      const PeerStore& peers, TimeS now,
                                                      const BrakeOptions& options,
                                                      const PeerWidening& widen = {});

/// The peer brake (AgentOptions::peer_brake) for a collision at t_hit: the stop to commit once
/// neither a replan started now (taking over at point_a) nor the stop itself can wait any longer
/// (t_hit - reaction_s), when the committed trajectory does not already stop as fast and the
/// stop is clearer of the peers than flying on; else nullopt.
[[nodiscard]] std::optional<BrakeChoice> brakeForPeer(const traj::UniformBspline& committed,
                                                      const PeerStore& peers, TimeS now,
                                                      TimeS t_hit, TimeS point_a,
                                                      const BrakeOptions& options,
                                                      const PeerWidening& widen = {});

/// Whether b may pass within r of c from t_from on (before its start and after its end b rests
/// at its end points, which the first and last segment cover). Conservative and sample-free:
/// each segment lies in the convex hull of its control points, so inside their bounding box.
[[nodiscard]] bool comesWithin(const traj::UniformBspline& b, const Vec3& c, TimeS t_from,
                               double r);

/// A ball holding the control points that shape b from t_from on (so b from then on): the
/// centre of their bounding box and the largest distance from it.
struct HullBall {
  Vec3 centre;
  double radius_m = 0.0;
};
[[nodiscard]] HullBall hullBall(const traj::UniformBspline& b, TimeS t_from);

}  // namespace swarmplan::swarm
