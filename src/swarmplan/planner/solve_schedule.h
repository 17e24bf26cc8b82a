// The solve schedule of one candidate (pipeline.h, SolveStep): an ordered list of attempts in
// place of nested retries. The schedule splits into groups, each a solve step followed by its
// retime steps:
//   - a group's solve runs at the nominal speed in its metric: the first group always, a later
//     one when the CHECK rejected the previous group's result (not when its path was too short),
//     evaluations remain, and its metric (μ) differs from every group's run so far;
//   - a retime step solves again at retime_factor times the previous attempt's speed, when that
//     attempt came out too fast (kSlower: infeasible, or usable but over the CHECK's limits test;
//     kSlowerIfInfeasible: infeasible) and evaluations remain;
//   - a group ends with the CHECK of its last result. The last group run gives the outcome,
//     with the evaluations of every attempt.
// Clock-free and map-free: the planner supplies the solve, limits and CHECK as callbacks.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "swarmplan/planner/pipeline.h"
#include "swarmplan/planner/plan_types.h"

namespace swarmplan::planner {

/// One optimization from the candidate's path at a speed, before the CHECK.
struct SolveAttempt {
  bool too_short = false;   ///< the path is too short to optimize at this speed: nothing ran
  bool usable = false;      ///< within the optimizer's tolerances (optim::OptimizeResult::usable)
  bool infeasible = false;  ///< the optimizer calls the result infeasible
  double cost = 0.0;
  int evaluations = 0;
  std::string note;
  traj::UniformBspline trajectory;
};

/// What the CHECK adds to an optimized trajectory.
struct CheckVerdict {
  CandidateVerdict verdict = CandidateVerdict::kFeasible;
  std::string note;  ///< "; CHECK: ..." on a failure, empty otherwise
};

/// One candidate's schedule; the planner fills every field from its options (planner_options.h).
struct SolveSchedule {
  std::vector<SolveStep> steps;    ///< PlannerOptions::pipeline.solve
  double retime_factor = 0.0;      ///< speed factor of each retime step
  double nominal_speed_mps = 0.0;  ///< the speed of each group's solve
  double mu = 0.0;                 ///< J_s's metric (0: every metric is plain)
  bool meets_peer = false;         ///< Algorithm 1's verdict on the candidate (kAuto)
  int evaluation_budget = 0;       ///< evaluations the candidate may spend (INT_MAX: no bound)
};

struct SolveCallbacks {
  std::function<SolveAttempt(double mu, double speed_mps)> solve;
  std::function<bool(const traj::UniformBspline&)> within_limits;  ///< the CHECK's limits test
  std::function<CheckVerdict(const traj::UniformBspline&)> check;  ///< the whole CHECK
};

/// The μ a solve step runs with.
[[nodiscard]] double stepMu(SolveStep step, double mu, bool meets_peer);

/// Runs the schedule; the outcome's path is left empty (the caller owns it).
[[nodiscard]] CandidateOutcome runSolveSchedule(const SolveSchedule& schedule,
                                                const SolveCallbacks& callbacks);

}  // namespace swarmplan::planner
