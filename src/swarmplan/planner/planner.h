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
#include "swarmplan/planner/solve_schedule.h"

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

  // The stages of plan(), in order.
  /// Clamps the requested goal to the map and slides it back towards the start out of the
  /// inflated obstacles; nullopt when no free goal is left.
  /// The point aimed at: along the guide's route when the request has a goal, else local_goal.
  [[nodiscard]] Vec3 aimPoint(const PlanRequest& request);
  /// L5: the nearest point to the aim clear of the peers' rest points (the aim itself when it is
  /// the final goal, when it is clear, or when no clear point is found).
  [[nodiscard]] Vec3 yieldRestPoints(const PlanRequest& request, const Vec3& aim) const;
  [[nodiscard]] std::optional<LocalGoal> clampLocalGoal(const PlanRequest& request,
                                                        const Vec3& aim) const;
  /// Topo-PRM, falling back to A* (towards goals stepped back to the start) and to the straight
  /// line (start inside the inflation margin only).
  [[nodiscard]] FrontEnd runFrontEnd(const PlanRequest& request, const LocalGoal& goal) const;
  /// A* towards the goal, then towards goals stepped back along `back` (goal in a pocket).
  [[nodiscard]] AStarFallback astarFallback(const Vec3& start, const LocalGoal& goal) const;
  /// L9: adds the committed way to front->paths (in length order) when it applies.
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
  /// The earliest time a trajectory comes within J_w's C of a peer, and that peer.
  struct PeerConflict {
    double t_s;
    const traj::PeerTrajectory* peer;
  };
  [[nodiscard]] std::optional<PeerConflict> earliestPeerConflict(const traj::UniformBspline& failed,
                                                                 const PlanRequest& request) const;
  /// L6: paths start -> beside the peer of `failed`'s earliest conflict -> local goal, on either
  /// side (see PlannerOptions::peer_detours); empty without room.
  [[nodiscard]] std::vector<Path> peerDetours(const traj::UniformBspline& failed,
                                              const PeerConflict& conflict,
                                              const PlanRequest& request) const;
  /// L7: the way of `failed` from the start to the furthest point before its earliest peer
  /// conflict that keeps C from every peer from then on (nullopt without such a point at least
  /// waiting_min_ahead_m ahead and waiting_min_gain_m nearer the goal than committed_rest); the
  /// path ends at the stop point.
  [[nodiscard]] std::optional<Path> waitingPath(const traj::UniformBspline& failed,
                                                const PeerConflict& conflict,
                                                const PlanRequest& request) const;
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
  /// One solve of the schedule: the path's initial spline at `speed_mps`, minimized in metric mu.
  [[nodiscard]] SolveAttempt solveOnce(const Path& path, const PlanRequest& request,
                                       const optim::OptimizerOptions& options, double mu,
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
  Clock clock_;
  frontend::TopoPrm topo_;
  frontend::AStar astar_;
  /// Routes to the last 32 final goals (a replayed benchmark alternates between drones).
  std::vector<GuidePath> guides_;
};

}  // namespace swarmplan::planner
