#include "swarmplan/swarm/peer_store.h"

#include <algorithm>
#include <cmath>

namespace swarmplan::swarm {

bool sameFrom(const traj::UniformBspline& a, const traj::UniformBspline& b, TimeS t) {
  if (a.empty() || b.empty() || a.degree() != b.degree()) return false;
  if (std::abs(a.knotSpan() - b.knotSpan()) > 1e-12 * std::max(1.0, a.knotSpan())) return false;
  const double offset = (b.startTime() - a.startTime()) / a.knotSpan();
  const long k = std::lround(offset);
  if (std::abs(offset - static_cast<double>(k)) > 1e-6) return false;
  double u = 0.0;
  const int first = std::max(0, b.locate(std::max(t, b.startTime()), &u));
  if (first + k < 0) return false;
  // Index i of b is index i + k of a. Past the end of the shorter one, the longer one may only
  // repeat the shorter one's last point, and only if the shorter one ends at rest there (an
  // end extended with rest points is the same trajectory: Agent::extendCommittedTo).
  const auto pointA = [&](long i) { return a.controlPoint(static_cast<int>(i + k)); };
  const long n_b = b.numControlPoints(), n_a_in_b = a.numControlPoints() - k;
  const long common = std::min(n_b, n_a_in_b);
  for (long i = first; i < common; ++i) {
    if ((pointA(i) - b.controlPoint(static_cast<int>(i))).norm() > 1e-9) return false;
  }
  if (n_b == n_a_in_b) return true;
  const auto atRestEnd = [](const traj::UniformBspline& s, long n) {
    for (long i = n - s.degree(); i < n - 1; ++i) {
      if (i < 0 ||
          (s.controlPoint(static_cast<int>(i)) - s.controlPoint(static_cast<int>(n - 1))).norm() >
              1e-9) {
        return false;
      }
    }
    return true;
  };
  if (n_b < n_a_in_b) {  // a is longer
    if (!atRestEnd(b, n_b)) return false;
    const Vec3 last = b.controlPoint(static_cast<int>(n_b - 1));
    for (long i = n_b; i < n_a_in_b; ++i) {
      if ((pointA(i) - last).norm() > 1e-9) return false;
    }
    return true;
  }
  if (!atRestEnd(a, a.numControlPoints())) return false;
  const Vec3 last = a.controlPoint(a.numControlPoints() - 1);
  // (b may start after a's end: n_a_in_b < 0; b's points before `first` do not matter.)
  for (long i = std::max(n_a_in_b, static_cast<long>(first)); i < n_b; ++i) {
    if ((b.controlPoint(static_cast<int>(i)) - last).norm() > 1e-9) return false;
  }
  return true;
}

PeerStore::PeerStore(int own_id, PeerStoreOptions options) : own_id_(own_id), options_(options) {}

InsertResult PeerStore::reject(MessageVerdict verdict, bool plausible) {
  ++rejected_;
  ++by_reason_[toString(verdict)];
  return InsertResult{verdict, plausible, false};
}

InsertResult PeerStore::accept(const traj::TrajectoryMsg& msg, TimeS now) {
  const MessageVerdict v = checkMessage(msg, own_id_, now, options_.check);
  if (v != MessageVerdict::kAccepted) return reject(v, false);
  Peer& peer = peers_[msg.agent_id];
  if (!takeToken(peer.sender, now, options_.check)) {
    return reject(MessageVerdict::kRateLimited, true);
  }
  const MessageVerdict order = checkOrder(peer.sender, msg, options_.check);
  if (order != MessageVerdict::kAccepted) return reject(order, true);
  recordAccepted(peer.sender, msg);
  PeerEntry entry{msg, msg.toBspline(), now};
  InsertResult r{MessageVerdict::kAccepted, true, false};
  if (msg.isCommitted()) {
    r.unchanged = peer.committed && sameFrom(peer.committed->traj, entry.traj, now);
    // An unchanged re-publication keeps the stored copy (bit for bit what planning used so far),
    // only refreshed; a `new` one under check was dropped by the sender either way.
    if (r.unchanged) {
      peer.committed->received_s = now;
    } else {
      peer.committed = std::move(entry);
    }
    peer.pending_new.reset();
  } else {
    peer.pending_new = std::move(entry);
  }
  ++accepted_;
  if (r.unchanged) ++unchanged_;
  return r;
}

std::optional<std::string> PeerStore::insert(const traj::TrajectoryMsg& msg, TimeS now) {
  const InsertResult r = accept(msg, now);
  if (r.accepted()) return std::nullopt;
  return toString(r.verdict);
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
