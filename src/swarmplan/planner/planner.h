// The complete planner of one drone (paper Sec. III): topological front end (UVD Topo-PRM, A*
// fallback), Algorithm 1 ("Pure") against the peers' trajectories, one B-spline optimization
// per surviving candidate (eq. 5-7, NLopt L-BFGS), CHECK of every result, lowest feasible cost
// wins. Clock-free: timings are recorded only through an injected clock.
#pragma once

#include <algorithm>
#include <functional>

#include "swarmplan/frontend/astar.h"
#include "swarmplan/frontend/topo_prm.h"
#include "swarmplan/map/distance_field.h"
#include "swarmplan/map/occupancy_grid.h"
#include "swarmplan/optim/bspline_optimizer.h"
#include "swarmplan/planner/plan_types.h"

namespace swarmplan::planner {

struct PlannerOptions {
  frontend::TopoPrmOptions topo;
  frontend::AStarOptions astar;
  optim::OptimizerOptions optimizer;
  double radius_m = 0.2;           ///< own body radius
  double knot_span_s = 0.15;       ///< dt of every trajectory (the agent's knot grid)
  double nominal_speed_mps = 1.7;  ///< timing of the initial spline of a candidate path
  double nominal_accel_mps2 = 1.2;
  double safety_margin_m = 0.1;  ///< CHECK: peers farther than r_i + r_k + margin
  /// CHECK: obstacle clearance (in the check field) >= radius + margin. Covers the tracking error
  /// of the controller (a few cm) and the chord between check samples. A voxel ESDF check field
  /// may overestimate the clearance by up to resolution * sqrt(3) (measured: 0.24 m at 0.2 m,
  /// map_obstacle_field_test); the exact map::ObstacleField does not.
  double obstacle_margin_m = 0.05;
  /// The part of the margin never given up: from a start closer than radius + obstacle_margin_m
  /// the CHECK asks only for the start's clearance (optim::relaxedClearance), down to
  /// radius + obstacle_floor_margin_m.
  double obstacle_floor_margin_m = 0.05;
  /// radius + obstacle_margin_m: the CHECK clearance from a start that has it.
  [[nodiscard]] double requiredClearanceM() const { return radius_m + obstacle_margin_m; }
  /// The lowest the relaxed CHECK clearance goes: radius + min(floor margin, margin).
  [[nodiscard]] double floorClearanceM() const {
    return radius_m + std::min(obstacle_floor_margin_m, obstacle_margin_m);
  }
  double goal_backoff_m = 1.0;   ///< step of the local-goal fallback when no path exists
  int max_speed_reductions = 2;  ///< re-time a too-fast candidate this many times
  /// Candidates are optimized shortest path first; stop once this many are feasible (0: optimize
  /// every candidate, as the paper's parallel back end does). The rest are recorded as skipped.
  int stop_after_feasible = 1;
  /// Optimizer evaluations (summed over candidates and retries) after which a replan starts no
  /// further optimization: bounds the latency of a failing replan (0: no bound).
  int max_evaluations_per_plan = 900;
  double speed_reduction = 0.75;  ///< nominal speed factor per reduction
  double pure_step_s = 0.05;      ///< Algorithm 1 sampling step
  double check_step_s = 0.02;     ///< CHECK sampling step
};

/// Wall-clock reader in seconds, injected by callers that want a timing breakdown.
using Clock = std::function<double()>;

class Planner final : public TrajectoryPlanner {
 public:
  /// The maps must outlive the planner. `inflated` is the occupancy inflated by the radius (+
  /// margin) for the front end; `field` the ESDF of the obstacles for optimization and CHECK.
  Planner(PlannerOptions options, const map::OccupancyGrid* inflated,
          const map::DistanceField* field, Clock clock = {});

  PlanResult plan(const PlanRequest& request) override;
  /// CHECK measures obstacle clearance in `field` (must outlive the planner) instead of the
  /// optimizer's field: the exact map::ObstacleField when the obstacle shapes are known.
  /// nullptr restores the optimizer's field.
  void setCheckField(const map::DistanceField* field) { check_field_ = field; }
  [[nodiscard]] const PlannerOptions& options() const { return options_; }

 private:
  [[nodiscard]] double now() const { return clock_ ? clock_() : 0.0; }
  /// Algorithm 1: does `path`, flown at the nominal speed from the request start, collide with
  /// any peer trajectory?
  [[nodiscard]] bool collidesWithPeers(const Path& path, const PlanRequest& request) const;
  /// Optimizes one candidate, re-timing it slower while it is infeasible and evaluations of the
  /// replan's budget remain (the first attempt always runs).
  CandidateOutcome optimizeCandidate(const Path& path, const PlanRequest& request,
                                     int evaluation_budget) const;

  PlannerOptions options_;
  const map::OccupancyGrid* inflated_;
  const map::DistanceField* field_;
  const map::DistanceField* check_field_ = nullptr;
  Clock clock_;
  frontend::TopoPrm topo_;
  frontend::AStar astar_;
};

}  // namespace swarmplan::planner
