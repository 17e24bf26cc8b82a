// The complete planner of one drone (paper Sec. III): topological front end (UVD Topo-PRM, A*
// fallback), Algorithm 1 ("Pure") against the peers' trajectories, one B-spline optimization
// per surviving candidate (eq. 5-7, NLopt L-BFGS), CHECK of every result, lowest feasible cost
// wins. Clock-free: timings are recorded only through an injected clock.
//
// plan() runs named stages that pass values: clampLocalGoal -> runFrontEnd -> meetPeers
// (Algorithm 1) -> optimizeCandidates (back end + CHECK, planner_back_end.cc) -> chooseResult.
// Every candidate ends with a CandidateVerdict; a failed replan's PlanStatus is failureStatus of
// the verdicts.
#pragma once

#include <algorithm>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "swarmplan/frontend/astar.h"
#include "swarmplan/frontend/topo_prm.h"
#include "swarmplan/map/distance_field.h"
#include "swarmplan/map/occupancy_grid.h"
#include "swarmplan/optim/bspline_optimizer.h"
#include "swarmplan/optim/trajectory_checks.h"
#include "swarmplan/planner/guide_path.h"
#include "swarmplan/planner/pipeline.h"
#include "swarmplan/planner/plan_types.h"
#include "swarmplan/planner/planner_options.h"
#include "swarmplan/planner/planner_stages.h"
#include "swarmplan/planner/solve_schedule.h"

namespace swarmplan::planner {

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
  /// optimizer's field: the exact map::ObstacleField when the obstacle shapes are known, the
  /// own map's map::BoxClearance with perception. nullptr restores the optimizer's field.
  void setCheckField(const map::DistanceField* field) { check_field_ = field; }
  /// CHECK also measures the clearance of the first options().known_window_s of a trajectory in
  /// `field` (must outlive the planner), where unobserved space counts as an obstacle (the own
  /// map's map::BoxClearance with its observation flags). nullptr: no such check.
  void setKnownField(const map::DistanceField* field) { known_field_ = field; }
  [[nodiscard]] const PlannerOptions& options() const { return options_; }

 private:
  /// The local goal after clampLocalGoal, with the direction the fallbacks step back along.
  struct LocalGoal {
    Vec3 goal;        ///< free in the inflated grid, or at least radius_m from any obstacle
    Vec3 back;        ///< start - (requested goal clamped to the map)
    double back_len;  ///< |back|
  };
  /// What the front end hands on: candidate paths (shortest first) or why there are none.
  struct FrontEnd {
    std::vector<Path> paths;
    Vec3 local_goal;  ///< where the paths end (A* may have stepped it back)
    bool used_astar = false;
    int topo_paths = 0;  ///< paths Topo-PRM returned (0 also when it did not run)
    PlanStatus failure = PlanStatus::kSuccess;  ///< != kSuccess when paths is empty
    std::string reason;
  };
  /// The A* fallback's answer and the goal it reached (the local goal when it failed).
  struct AStarFallback {
    frontend::AStarResult result;
    Vec3 goal;
  };
  [[nodiscard]] double now() const { return clock_ ? clock_() : 0.0; }
  /// The clearance the known window asks of a trajectory from `req`'s start to the unobserved
  /// voxels (known field set).
  [[nodiscard]] optim::ClearanceRule unobservedRule(const PlanRequest& req, double t0_s) const;
  /// The first sample of `trajectory` closer to unobserved space than unobservedRule() allows
  /// plus extra_m, over its whole duration; nullopt without a known field or when there is none.
  [[nodiscard]] std::optional<double> firstUnobservedTime(const traj::UniformBspline& trajectory,
                                                          const PlanRequest& req,
                                                          double extra_m) const;
  [[nodiscard]] StageContext context() const { return {options_, *inflated_, *field_}; }

  // The stages of plan(), in order.
  /// Clamps the requested goal to the map and slides it back towards the start out of the
  /// inflated obstacles; nullopt when no free goal is left.
  /// The point aimed at: along the guide's route when the request has a goal, else local_goal.
  [[nodiscard]] Vec3 aimPoint(const PlanRequest& request);
  /// The aim rules the planner runs (pipeline.h): guide, then yield_rest_points.
  [[nodiscard]] Vec3 aimAt(const PlanRequest& request);
  [[nodiscard]] std::optional<LocalGoal> clampLocalGoal(const PlanRequest& request,
                                                        const Vec3& aim) const;
  /// Topo-PRM, falling back to A* (towards goals stepped back to the start) and to the straight
  /// line (start inside the inflation margin only).
  [[nodiscard]] FrontEnd runFrontEnd(const PlanRequest& request, const LocalGoal& goal) const;
  /// A* towards the goal, then towards goals stepped back along `back` (goal in a pocket).
  [[nodiscard]] AStarFallback astarFallback(const Vec3& start, const LocalGoal& goal) const;
  /// Source committed_way: adds the committed way to front->paths (in length order).
  void addCommittedWay(const PlanRequest& request, FrontEnd* front) const;
  /// Algorithm 1's test for every path (meetsPeer).
  [[nodiscard]] std::vector<bool> meetPeers(const std::vector<Path>& paths,
                                            const PlanRequest& request) const;
  /// Algorithm 1's test: the path, flown at the nominal speed, meets a peer (collidesWithPeers).
  [[nodiscard]] bool meetsPeer(const Path& path, const PlanRequest& request) const;
  /// The back end, shortest path first: skipped (enough feasible / budget spent), pruned
  /// (Algorithm 1 "Pure": it meets a peer, and not every path does), or optimized and CHECKed;
  /// one outcome per path, in order. `meets`: meetPeers(paths). `known`: an outcome already
  /// computed for one of the paths (the lazy straight candidate).
  [[nodiscard]] std::vector<CandidateOutcome> optimizeCandidates(
      std::vector<Path> paths, const std::vector<bool>& meets, const PlanRequest& request,
      const CandidateOutcome* known = nullptr) const;
  /// The lazy front end applies: the straight way start -> goal is in sight in the inflated grid,
  /// survives Algorithm 1 and the back end stops at the first feasible candidate.
  [[nodiscard]] bool lazyStraightApplies(const PlanRequest& request, const Vec3& goal) const;
  /// Evaluations a replan may still spend after `spent` (no bound: INT_MAX).
  [[nodiscard]] int remainingBudget(int spent) const {
    return options_.max_evaluations_per_plan > 0 ? options_.max_evaluations_per_plan - spent
                                                 : std::numeric_limits<int>::max();
  }
  /// Lowest feasible cost (the first of equal ones); -1 when none is feasible.
  [[nodiscard]] static int chooseResult(const std::vector<CandidateOutcome>& candidates);

  // Helpers of the stages.
  /// Algorithm 1 for one path: does it, flown at the nominal speed from the request start,
  /// collide with any peer trajectory?
  [[nodiscard]] bool collidesWithPeers(const Path& path, const PlanRequest& request) const;
  /// Optimizes one candidate by the solve schedule (solve_schedule.h) and CHECKs the result.
  /// meets_peer: the caller's Algorithm 1 verdict (the schedule's kAuto metric).
  CandidateOutcome optimizeCandidate(Path path, const PlanRequest& request, int evaluation_budget,
                                     bool meets_peer) const;
  /// One solve of the schedule: the path's initial spline at `speed_mps`, minimized with
  /// `options` (its smoothness_preconditioner_mu is the attempt's metric).
  [[nodiscard]] SolveAttempt solveOnce(const Path& path, const PlanRequest& request,
                                       const optim::OptimizerOptions& options,
                                       double speed_mps) const;
  /// CHECK of an optimized trajectory: limits, obstacle clearance, peer distance (first failure
  /// wins).
  [[nodiscard]] CheckVerdict check(const traj::UniformBspline& trajectory,
                                   const PlanRequest& request) const;
  /// The CHECK's limits test (v_max, a_max, sampled at half the CHECK step).
  [[nodiscard]] optim::LimitsReport limitsCheck(const traj::UniformBspline& trajectory) const;

  PlannerOptions options_;
  const map::OccupancyGrid* inflated_;
  const map::DistanceField* field_;
  const map::DistanceField* check_field_ = nullptr;
  const map::DistanceField* known_field_ = nullptr;
  Clock clock_;
  frontend::TopoPrm topo_;
  frontend::AStar astar_;
  /// Routes to the last 32 final goals (a replayed benchmark alternates between drones).
  std::vector<GuidePath> guides_;
};

}  // namespace swarmplan::planner
