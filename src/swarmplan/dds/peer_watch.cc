#include "swarmplan/dds/peer_watch.h"

#include <algorithm>

namespace swarmplan::dds {

using Status = DroneStateMsg::Status;

void PeerWatch::poll(double now) {
  for (const DroneStateMsg& st : transport.pollStates(now)) {
    if (st.agent_id >= drones) continue;              // not a drone of this scenario (a tool)
    if (px4 && st.status == Status::kIdle) continue;  // taking off under its start
    liveness.onState(st.agent_id, now, st.status == Status::kDone);
    holds.onState(st.agent_id, st.position_m);
    last_status[st.agent_id] = st.status;
    fresh.push_back(st);
  }
  for (int lost : liveness.update(now)) {
    const auto hold = px4 ? holds.holdFor(lost, now) : std::nullopt;
    if (hold) held.push_back(*hold);
    log(hold ? fmt::format("peer {} lost: no state for {:.1f} s; PX4 holds it where it was "
                           "last heard: a stop there of radius {:.2f} m",
                           lost, timeout_s, hold->radius_m)
             : fmt::format("peer {} lost: no state for {:.1f} s; keeping its last committed "
                           "trajectory as an obstacle",
                           lost, timeout_s));
  }
}

bool PeerWatch::settled() const {
  const std::vector<int> lost = liveness.lostPeers();
  for (const auto& [id, st] : last_status) {
    if (st == Status::kFlying && std::find(lost.begin(), lost.end(), id) == lost.end()) {
      return false;
    }
  }
  return true;
}

}  // namespace swarmplan::dds
