// Shared pieces of the planner's scene tests: peers on straight lines.
#pragma once

#include "swarmplan/traj/peer_trajectory.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::planner::testing {

/// A peer flying from `from` to `to` in `duration_s`, from t = 0, at rest at its ends.
inline traj::PeerTrajectory movingPeer(const Vec3& from, const Vec3& to, double duration_s) {
  traj::PathFitOptions fit;
  fit.nominal_speed_mps = (to - from).norm() / duration_s;
  fit.knot_span_s = 0.15;
  traj::KinematicState s;
  s.pos_m = from;
  traj::PeerTrajectory p;
  p.traj = traj::pathToBspline({from, to}, s, 0.0, fit);
  p.agent_id = 1;
  return p;
}

}  // namespace swarmplan::planner::testing
