#include "swarmplan/swarm/peer_store.h"

#include <fmt/format.h>

#include <cmath>

namespace swarmplan::swarm {

PeerStore::PeerStore(int own_id, PeerStoreOptions options) : own_id_(own_id), options_(options) {}

std::optional<std::string> PeerStore::reject(const std::string& category, std::string reason) {
  ++rejected_;
  ++by_reason_[category];
  return reason;
}

std::optional<std::string> PeerStore::insert(const traj::TrajectoryMsg& msg, TimeS now) {
  if (msg.agent_id < 0 || msg.agent_id > options_.max_agent_id) {
    return reject("bad_id", fmt::format("impossible agent id {}", msg.agent_id));
  }
  if (msg.agent_id == own_id_) return reject("own_id", "message carries this drone's own id");
  if (auto reason = msg.validate(options_.limits)) return reject("invalid", *reason);
  if (!std::isfinite(msg.stamp_s) || msg.stamp_s > now + options_.max_future_stamp_s) {
    return reject("future_stamp", fmt::format("stamp {} s is more than {} s ahead of now ({} s)",
                                              msg.stamp_s, options_.max_future_stamp_s, now));
  }
  Peer& peer = peers_[msg.agent_id];
  if (peer.has_seq && msg.seq <= peer.last_seq) {
    return reject("stale", fmt::format("sequence {} not newer than {}", msg.seq, peer.last_seq));
  }
  PeerEntry entry{msg, msg.toBspline(), now};
  peer.last_seq = msg.seq;
  peer.has_seq = true;
  if (msg.kind == traj::TrajectoryMsg::Kind::kCommitted) {
    peer.committed = std::move(entry);
    peer.pending_new.reset();
  } else {
    peer.pending_new = std::move(entry);
  }
  ++accepted_;
  return std::nullopt;
}

void PeerStore::expire(TimeS now) {
  for (auto& [id, peer] : peers_) {
    if (peer.pending_new && now - peer.pending_new->received_s > options_.new_ttl_s) {
      peer.pending_new.reset();
    }
  }
}

std::vector<traj::PeerTrajectory> PeerStore::trajectories() const {
  std::vector<traj::PeerTrajectory> out;
  for (const auto& [id, peer] : peers_) {
    for (const auto* e : {&peer.committed, &peer.pending_new}) {
      if (*e) out.push_back(traj::PeerTrajectory{(*e)->traj, (*e)->msg.radius_m, id});
    }
  }
  return out;
}

std::vector<const PeerEntry*> PeerStore::entries(int peer_id) const {
  std::vector<const PeerEntry*> out;
  const auto it = peers_.find(peer_id);
  if (it == peers_.end()) return out;
  if (it->second.committed) out.push_back(&*it->second.committed);
  if (it->second.pending_new) out.push_back(&*it->second.pending_new);
  return out;
}

std::vector<int> PeerStore::peerIds() const {
  std::vector<int> ids;
  for (const auto& [id, peer] : peers_) {
    if (peer.committed || peer.pending_new) ids.push_back(id);
  }
  return ids;
}

}  // namespace swarmplan::swarm
