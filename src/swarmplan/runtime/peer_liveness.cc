#include "swarmplan/runtime/peer_liveness.h"

#include <cmath>

#include "swarmplan/common/check.h"

namespace swarmplan::runtime {

PeerLiveness::PeerLiveness(double timeout_s) : timeout_s_(timeout_s) {
  SP_CHECK(std::isfinite(timeout_s) && timeout_s > 0.0, "peer timeout {} must be > 0", timeout_s);
}

void PeerLiveness::onState(int peer, TimeS now_s, bool done) {
  Peer& p = peers_[peer];
  if (p.lost) {
    p.lost = false;
    ++recovered_count_;
  }
  p.last_s = now_s;
  p.done = done;
}

std::vector<int> PeerLiveness::update(TimeS now_s) {
  std::vector<int> newly;
  for (auto& [id, p] : peers_) {
    if (p.lost || p.done) continue;
    if (now_s - p.last_s > timeout_s_) {
      p.lost = true;
      ++lost_count_;
      newly.push_back(id);
    }
  }
  return newly;
}

std::vector<int> PeerLiveness::lostPeers() const {
  std::vector<int> out;
  for (const auto& [id, p] : peers_) {
    if (p.lost) out.push_back(id);
  }
  return out;
}

}  // namespace swarmplan::runtime
