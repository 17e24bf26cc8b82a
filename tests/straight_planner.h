// A scripted TrajectoryPlanner for Agent tests: a straight line from point A to the request's
// local goal at 1 m/s on the given knot span, at rest at the end. Records what it was asked.
#pragma once

#include <cstddef>
#include <vector>

#include "swarmplan/planner/plan_types.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::testing {

class StraightPlanner final : public planner::TrajectoryPlanner {
 public:
  explicit StraightPlanner(double dt = 0.15) : dt_(dt) {}
  planner::PlanResult plan(const planner::PlanRequest& req) override {
    ++calls;
    last_peers = req.peers.size();
    goals.push_back(req.local_goal);
    planner::PlanResult r;
    traj::PathFitOptions fit;
    fit.nominal_speed_mps = 1.0;
    fit.knot_span_s = dt_;
    r.trajectory =
        traj::pathToBspline({req.start.pos_m, req.local_goal}, req.start, req.start_time_s, fit);
    r.status = planner::PlanStatus::kSuccess;
    return r;
  }
  int calls = 0;
  std::size_t last_peers = 0;
  std::vector<Vec3> goals;  ///< the local goal of every request

 private:
  double dt_;
};

}  // namespace swarmplan::testing
