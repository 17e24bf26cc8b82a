// The options of one drone's planner (planner.h), with the liveness pipeline it runs.
#pragma once

#include <algorithm>

#include "swarmplan/frontend/astar.h"
#include "swarmplan/frontend/topo_prm.h"
#include "swarmplan/optim/bspline_optimizer.h"
#include "swarmplan/planner/guide_path.h"
#include "swarmplan/planner/pipeline.h"

namespace swarmplan::planner {

struct PlannerOptions {
  frontend::TopoPrmOptions topo;
  frontend::AStarOptions astar{.max_expansions = 60000};  ///< bounds a failing replan's latency
  optim::OptimizerOptions optimizer;
  double radius_m = 0.2;      ///< own radius as planned: the body's plus tracking_bound_m
  /// b, the part of radius_m that is the vehicle's tracking bound, not body (VehicleSpec): the
  /// relaxed CHECKs (a start already too close) never go below the body's clearances.
  double tracking_bound_m = 0.0;
  double knot_span_s = 0.15;  ///< dt of every trajectory (the agent's knot grid)
  /// Timing of the initial spline of a candidate path: this fraction of optimizer.cost's v_max
  /// and a_max.
  double nominal_speed_fraction = 0.85;
  double nominal_accel_fraction = 0.6;
  [[nodiscard]] double nominalSpeedMps() const {
    return nominal_speed_fraction * optimizer.cost.v_max_mps;
  }
  [[nodiscard]] double nominalAccelMps2() const {
    return nominal_accel_fraction * optimizer.cost.a_max_mps2;
  }
  double safety_margin_m = 0.1;  ///< CHECK: peers farther than r_i + r_k + margin
  /// CHECK: obstacle clearance (in the check field) >= radius + margin + map_error_m. Covers the
  /// tracking error of the controller (a few cm) and the chord between check samples.
  double obstacle_margin_m = 0.05;
  /// The part of the margin never given up: from a start closer than requiredClearanceM() the
  /// CHECK asks only for the start's clearance, rising (escape_accel_mps2), and never below
  /// floorClearanceM() unless the start is below it already (then it may not go deeper).
  double obstacle_floor_margin_m = 0.05;
  /// From a start closer than requiredClearanceM(), the clearance asked of the trajectory at
  /// dt after its start rises from the start's (less 1 cm) by escape_accel_mps2 * dt^2 / 2 up to
  /// requiredClearanceM(): a drone that braked close to an obstacle must get back out, it may not
  /// stay close along a whole trajectory (optim::ClearanceRule).
  double escape_accel_mps2 = 0.5;
  /// epsilon: how much the check field may overestimate the true clearance (0 for the exact
  /// shapes; with perception the stated bound of the own voxel map, design.md section 8). Not a
  /// key: setup derives it (perception.check_allowance_m).
  double map_error_m = 0.0;
  /// With perception: the first known_window_s of every trajectory must keep knownClearanceM()
  /// in observed space too (unobserved voxels count as obstacles there, Planner::setKnownField),
  /// so that a stop begun at the next frame comes to rest in space the drone has seen free. Not a
  /// key: setup derives it from the camera period, the brake's reaction and v_max / brake decel.
  double known_window_s = 0.0;
  /// radius + obstacle_margin_m + map_error_m: the CHECK clearance from a start that has it.
  [[nodiscard]] double requiredClearanceM() const {
    return radius_m + obstacle_margin_m + map_error_m;
  }
  /// The clearance the known window asks to the voxels never observed: requiredClearanceM()
  /// less map_error_m. A never-observed voxel counts as its whole box, so whatever it holds lies
  /// inside it and the box distance has no map error; the occupied voxels, which do, are held to
  /// requiredClearanceM() by the CHECK over the whole trajectory.
  [[nodiscard]] double knownClearanceM() const { return requiredClearanceM() - map_error_m; }
  /// floorClearanceM() less map_error_m, for the same reason.
  [[nodiscard]] double knownFloorClearanceM() const { return floorClearanceM() - map_error_m; }
  /// The body's radius + map_error_m + min(floor margin, margin): at it the true clearance is
  /// still the body's radius plus the floor margin.
  [[nodiscard]] double floorClearanceM() const {
    return radius_m - tracking_bound_m + map_error_m +
           std::min(obstacle_floor_margin_m, obstacle_margin_m);
  }
  /// The lowest the relaxed peer CHECK goes, against a peer planned with `peer_radius_m`: the
  /// bodies' touching distance (peers are taken to fly the same bound b) plus 1 mm.
  [[nodiscard]] double floorSeparationM(double peer_radius_m) const {
    return radius_m + peer_radius_m - 2.0 * tracking_bound_m + 1e-3;
  }
  double goal_backoff_m = 1.0;  ///< step of the local-goal fallback when no path exists
  /// Candidates are optimized shortest path first; stop once this many are feasible (0: optimize
  /// every candidate, as the paper's parallel back end does). The rest are recorded as skipped.
  int stop_after_feasible = 1;
  /// Optimizer evaluations (summed over candidates and retries) after which a replan starts no
  /// further optimization: bounds the latency of a failing replan (0: no bound).
  int max_evaluations_per_plan = 900;
  double pure_step_s = 0.05;   ///< Algorithm 1 sampling step
  double check_step_s = 0.02;  ///< CHECK sampling step
  /// The liveness pipeline: aim rules, candidate sources and the solve schedule (pipeline.h).
  Pipeline pipeline = pipelineOf(Profile::kDefault);
  double retime_factor = 0.75;  ///< nominal speed factor of each retime step of the schedule
  GuideOptions guide;           ///< the route to PlanRequest::goal (aim rule guide)
  /// Aim rule yield_rest_points (aim_rules.h): an aim point that is not the final goal moves to
  /// the nearest point at least J_w's C (in J_w's ellipsoidal metric) from every peer's rest
  /// point (the end of each stored trajectory), searched on rings rest_step_m apart.
  double rest_step_m = 0.2;
  double rest_min_ahead_m = 1.0;  ///< no aim closer to the start than this (then keep the aim)
  /// Source peer_detours: two paths pass the first optimized candidate's earliest peer conflict
  /// (within J_w's C) on either side, C + detour_extra_m off the peer's position then.
  double detour_extra_m = 0.3;
  /// Source waiting: at least this many evaluations are left for the waiting plan.
  int waiting_evaluations = 150;
  double waiting_min_ahead_m = 0.3;  ///< no waiting plan stopping closer to the start than this
  double waiting_min_gain_m = 0.3;   ///< ... or not this much nearer the goal than committed_rest
  /// Aim rule pin_goal: a plan to the final goal from within this distance of it ends at rest
  /// exactly there (optim::OptimizerOptions::end_fixed).
  double pin_goal_within_m = 2.0;
};

/// The planner section of a scenario (the optimizer's rows are its own section).
const ParamTable<PlannerOptions>& plannerParams();

}  // namespace swarmplan::planner
