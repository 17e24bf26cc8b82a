// The planning thread's view of its peers' DroneState streams (drone_runtime.cc): liveness,
// and with PX4 the holds of lost peers (runtime/lost_peer_hold.h).
#pragma once

#include <fmt/format.h>

#include <map>
#include <string>
#include <vector>

#include "swarmplan/dds/dds_transport.h"
#include "swarmplan/dds/drone_control.h"
#include "swarmplan/runtime/lost_peer_hold.h"
#include "swarmplan/runtime/peer_liveness.h"

namespace swarmplan::dds {

/// Progress lines on stderr, "[agent I t=T] ...", unless quiet.
struct DroneLog {
  int id = 0;
  bool verbose = true;
  RuntimeClock clock;
  void operator()(const std::string& line) const {
    if (verbose) fmt::print(stderr, "[agent {} t={:.2f}] {}\n", id, clock(), line);
  }
};

/// Peer liveness from the state topic; logs a peer that went silent.
/// With PX4 (o.px4): a peer still taking off (idle) is not in the swarm yet, a lost one is held
/// where it was last heard (runtime/lost_peer_hold.h), and `settled` tells when every peer heard
/// finished, stopped or was lost (then this drone may land).
struct PeerWatch {
  DdsTransport& transport;
  runtime::PeerLiveness liveness;
  int drones = 0;
  double timeout_s = 1.0;
  DroneLog log;
  bool px4 = false;
  runtime::LostPeerHolds holds{0.0, 0.0};
  std::vector<traj::TrajectoryMsg> held;  // stops of lost peers for the Agent's next step
  std::map<int, DroneStateMsg::Status> last_status;
  std::vector<DroneStateMsg> fresh;  // the states taken by the last poll, for the Agent's audit

  /// Takes the received states: liveness, last status, positions for the holds; logs losses.
  void poll(double now);
  /// Every peer heard is done, stopped or lost.
  [[nodiscard]] bool settled() const;
};

}  // namespace swarmplan::dds
