// Another agent's trajectory as seen by the planner (the k in J_w, paper eq. 6-7).
#pragma once

#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::traj {

/// A peer's planned trajectory in absolute time. Before its start and after its end the peer is
/// taken to be at rest at the start / end point (UniformBspline clamps evaluation times).
struct PeerTrajectory {
  UniformBspline traj;
  /// Peer body radius (collision sphere) in metres.
  double radius_m = 0.2;
  int agent_id = -1;
};

}  // namespace swarmplan::traj
