#include "swarmplan/runtime/lost_peer_hold.h"

namespace swarmplan::runtime {

void LostPeerHolds::onTrajectory(const traj::TrajectoryMsg& m) {
  Peer& p = peers_[m.agent_id];
  p.seq = std::max(p.seq, m.seq);
  p.radius_m = m.radius_m;
}

void LostPeerHolds::onState(int peer, const Vec3& position) { peers_[peer].position = position; }

std::optional<traj::TrajectoryMsg> LostPeerHolds::holdFor(int peer, double now_s) const {
  const auto it = peers_.find(peer);
  if (it == peers_.end() || !it->second.position) return std::nullopt;
  traj::TrajectoryMsg m;
  m.agent_id = peer;
  m.seq = it->second.seq + 1;
  m.kind = traj::TrajectoryMsg::Kind::kBrake;
  m.stamp_s = now_s;
  m.dt_s = 0.1;
  m.start_time_s = now_s - 0.5;  // a committed spline starts a little behind now
  m.degree = 3;
  m.control_points.assign(8, *it->second.position);
  m.radius_m = (it->second.radius_m > 0.0 ? it->second.radius_m : default_radius_m_) + margin_m_;
  return m;
}

}  // namespace swarmplan::runtime
