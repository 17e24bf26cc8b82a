// One drone flown alone from its start to its goal by receding-horizon replanning with perfect
// tracking (no dynamics, no peers): the planner's own test bench and `swarmplan plan`.
#pragma once

#include <functional>
#include <vector>

#include "swarmplan/config/scenario.h"
#include "swarmplan/planner/plan_types.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::run {

struct SingleFlightSample {
  double t_s = 0.0;
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();
};

struct SingleFlight {
  std::vector<SingleFlightSample> samples;      ///< the executed trajectory, every step_s
  std::vector<traj::UniformBspline> committed;  ///< every trajectory the drone committed
  std::vector<planner::PlanResult> plans;       ///< every plan call (candidates, timing)
  bool reached_goal = false;
  double travel_time_s = 0.0;
  double min_clearance_m = 0.0;  ///< exact, centre to obstacle surface
  double max_speed_mps = 0.0;
  double max_acceleration_mps2 = 0.0;
};

/// Flies agent `agent_index` of the scenario alone; planning time is not charged (perfect
/// tracking of the committed trajectory, replans every agent.replan_period_s). The clock, if
/// given, fills the timing breakdown of every plan.
SingleFlight flySingle(const config::Scenario& s, int agent_index, double step_s = 0.01,
                       const std::function<double()>& clock = {});

}  // namespace swarmplan::run
