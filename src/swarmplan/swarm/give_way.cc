#include "swarmplan/swarm/give_way.h"

#include <algorithm>
#include <limits>

namespace swarmplan::swarm {
namespace {

/// Closest point to p on the segment a-b.
Vec3 closestOnSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 1e-12) return a;
  return a + std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) * ab;
}

/// Unit vector from the way toward p, horizontal where possible; on the way itself the right-hand
/// horizontal normal of the way's direction (every drone picks the same side).
Vec3 awayFrom(const Vec3& p, const Vec3& on_way, const Vec3& way_dir) {
  Vec3 w = p - on_way;
  w.z() *= 0.5;  // prefer sideways over up/down: altitude layers are often few
  if (w.norm() > 0.05) return w.normalized();
  Vec3 right(way_dir.y(), -way_dir.x(), 0.0);
  if (right.norm() < 1e-6) right = Vec3::UnitX();
  return right.normalized();
}

/// The trajectory rests (ends) within waiting_m of where the drone is: it has stopped.
bool restsWhereItIs(const Vec3& rest_point, const Vec3& position, const GiveWayOptions& options) {
  return (rest_point - position).norm() < options.waiting_m;
}

}  // namespace

bool isWaiting(const PeerIntent& peer, double goal_tolerance_m, const GiveWayOptions& options) {
  return restsWhereItIs(peer.rest_point, peer.position, options) &&
         (peer.rest_point - peer.goal).norm() > goal_tolerance_m;
}

std::optional<GiveWay> giveWay(const GiveWayQuery& me, std::span<const PeerIntent> peers,
                               const GiveWayOptions& options) {
  if (!options.enabled) return std::nullopt;
  const bool parked = (me.position - me.goal).norm() <= me.goal_tolerance_m;
  const bool stopped = !me.rest_point || restsWhereItIs(*me.rest_point, me.position, options);
  if (!parked && !stopped) return std::nullopt;
  std::optional<GiveWay> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const PeerIntent& k : peers) {
    if (k.id == me.id) continue;
    const double d = (k.position - me.position).norm();
    if (d > options.near_m || d >= best_d) continue;
    if (!parked && k.id > me.id) continue;  // priority: parked drones last, then by id
    if (!isWaiting(k, me.goal_tolerance_m, options)) continue;
    const Vec3 on_way = closestOnSegment(me.position, k.position, k.goal);
    const bool on_its_way = (me.position - on_way).norm() < options.lane_m;
    const bool at_its_goal = (me.position - k.goal).norm() < options.lane_m;
    if (!on_its_way && !at_its_goal) continue;
    const Vec3 way = k.goal - k.position;
    const Vec3 dir = way.norm() > 1e-6 ? Vec3(way.normalized()) : Vec3(Vec3::UnitX());
    // Off the way by aside_m, or off the peer's goal by aside_m when that is what it blocks.
    const Vec3 anchor = at_its_goal && !on_its_way ? k.goal : on_way;
    best = GiveWay{anchor + options.aside_m * awayFrom(me.position, anchor, dir), k.id};
    best_d = d;
  }
  return best;
}

std::vector<PeerIntent> peerIntents(const PeerStore& peers, const std::map<int, Vec3>& goals,
                                    TimeS now) {
  std::vector<PeerIntent> out;
  for (const int id : peers.peerIds()) {  // the stored entries, not copies of every spline
    const auto goal = goals.find(id);
    if (goal == goals.end()) continue;
    for (const PeerEntry* e : peers.entries(id)) {
      out.push_back({id, e->traj.position(now), e->traj.position(e->traj.endTime()), goal->second});
    }
  }
  return out;
}

}  // namespace swarmplan::swarm
