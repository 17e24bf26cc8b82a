// Which peers are still alive, from their DroneState streams: a peer whose states stop for
// longer than a timeout while it was not done is lost (its process died or its link broke). The
// planner keeps a lost peer's last committed trajectory as an obstacle (PeerStore never expires
// committed entries); this only notices and counts. Clock-free.
#pragma once

#include <map>
#include <vector>

#include "swarmplan/common/types.h"

namespace swarmplan::runtime {

class PeerLiveness {
 public:
  explicit PeerLiveness(double timeout_s);

  /// A state of `peer` received at now_s; `done` when it reports it finished (it may then
  /// stop publishing without being lost).
  void onState(int peer, TimeS now_s, bool done);
  /// Peers newly lost by now_s (each reported once per loss; a stream that resumes counts as
  /// recovered and may be lost again).
  std::vector<int> update(TimeS now_s);

  [[nodiscard]] int lostCount() const { return lost_count_; }
  [[nodiscard]] int recoveredCount() const { return recovered_count_; }
  /// Peers currently lost.
  [[nodiscard]] std::vector<int> lostPeers() const;
  [[nodiscard]] int knownPeers() const { return static_cast<int>(peers_.size()); }

 private:
  struct Peer {
    TimeS last_s = 0.0;
    bool done = false;
    bool lost = false;
  };
  double timeout_s_;
  std::map<int, Peer> peers_;
  int lost_count_ = 0;
  int recovered_count_ = 0;
};

}  // namespace swarmplan::runtime
