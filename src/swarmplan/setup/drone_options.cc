#include "swarmplan/setup/drone_options.h"

#include <algorithm>

#include "swarmplan/common/rng.h"
#include "swarmplan/setup/delay_parameters.h"

namespace swarmplan::setup {

planner::PlannerOptions plannerOptions(const config::Scenario& s) {
  planner::PlannerOptions p;
  p.radius_m = s.vehicle.radius_m;
  p.safety_margin_m = s.planner.safety_margin_m;
  p.topo.max_paths = s.planner.max_topo_paths;
  p.stop_after_feasible = s.planner.stop_after_feasible;
  // With perception the CHECK runs on the drone's voxel map, which needs the allowance.
  if (s.perception.enabled) {
    const double allowance = s.perception.check_allowance_m.value_or(0.5 * s.world.resolution_m);
    p.obstacle_margin_m += allowance;
    // A drone the map shows closer than that (it braked there, or the map grew around it) may
    // leave at its present clearance down to its radius: stuck there it would never get home.
    p.obstacle_floor_margin_m = 0.0;
  }
  p.astar.max_expansions = 60000;  // bounds a failing replan's latency
  p.pipeline = s.planner.pipeline;
  p.retime_factor = s.planner.retime_factor;
  p.optimizer.polish_swarm_margin_m = s.planner.polish_swarm_margin_m;
  p.optimizer.smoothness_preconditioner_mu = s.planner.smoothness_preconditioner_mu.value_or(
      s.perception.enabled ? 0.0 : optim::OptimizerOptions{}.smoothness_preconditioner_mu);
  p.optimizer.max_evaluations = s.planner.optimizer_evaluations;
  p.optimizer.relative_tolerance = s.planner.optimizer_relative_tolerance;
  p.optimizer.cost = s.planner.cost;  // λ's, J_c safe distance, J_w margin (eq. 5-7)
  p.optimizer.cost.v_max_mps = s.vehicle.v_max_mps;
  p.optimizer.cost.a_max_mps2 = s.vehicle.a_max_mps2;
  p.optimizer.cost.own_radius_m = s.vehicle.radius_m;
  p.nominal_speed_mps = s.planner.nominal_speed_fraction * s.vehicle.v_max_mps;
  p.nominal_accel_mps2 = 0.6 * s.vehicle.a_max_mps2;
  return p;
}

swarm::MessageCheckOptions messageCheckOptions(const config::Scenario& s) {
  swarm::MessageCheckOptions c;
  for (const auto& spec : s.agents) c.roster.push_back(spec.id);  // only the scenario's drones
  c.bounds_min = s.world.bounds.min;
  c.bounds_max = s.world.bounds.max;
  // Every drone of a scenario flies the same vehicle, so every drone knows the senders' limits;
  // an emergency stop decelerates at brake_decel_mps2, which may exceed a_max.
  c.v_max_mps = s.vehicle.v_max_mps;
  c.a_max_mps2 = std::max(s.vehicle.a_max_mps2, s.perception.brake_decel_mps2);
  return c;
}

swarm::AgentOptions agentOptions(const config::Scenario& s, int id) {
  swarm::AgentOptions a;
  a.id = id;
  a.goal = s.agents.at(static_cast<std::size_t>(id)).goal;
  a.radius_m = s.vehicle.radius_m;
  a.v_max_mps = s.vehicle.v_max_mps;
  a.delay_check = {.mode = s.planner.mode,
                   .rule = s.planner.failure_rule,
                   .window_s = deltaDcS(s),  // δ_DC
                   .t_max_s = tMaxS(s),      // t_max (x_max = v_max·t_max)
                   .danger_set = s.planner.danger_set};
  a.replan_period_s = s.planner.replan_period_s;
  a.horizon_m = s.planner.horizon_m;
  a.knot_span_s = plannerOptions(s).knot_span_s;
  const bool fixed = s.simulation.compute_model == config::ComputeModel::kFixed;
  a.plan_budget_s = fixed ? s.simulation.fixed_compute_ms * 1e-3 + 1e-3 : 0.05;
  a.goal_tolerance_m = s.simulation.goal_tolerance_m;
  a.separation_m = 2.0 * s.vehicle.radius_m + s.planner.safety_margin_m;
  a.brake_decel_mps2 = s.perception.brake_decel_mps2;
  a.give_way = s.planner.give_way;
  a.give_way.enabled = s.planner.pipeline.has(planner::AimRule::kGiveWay);
  a.peer_brake = s.planner.peer_brake;
  for (const auto& peer : s.agents) {
    if (peer.id != id) a.peer_goals[peer.id] = peer.goal;
  }
  a.seed = (s.planner.seed * 7919ULL + static_cast<std::uint64_t>(id)) ^ (s.simulation.seed << 20);
  if (s.simulation.start_stagger_s > 0.0) {
    a.start_delay_s = Rng(a.seed ^ 0x57A6ULL).uniform(0.0, s.simulation.start_stagger_s);
  }
  a.peers.check = messageCheckOptions(s);
  a.adaptive = s.planner.adaptive;
  a.republish_period_s = s.planner.republish_period_s;
  return a;
}

}  // namespace swarmplan::setup
