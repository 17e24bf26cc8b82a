// Back-end driver: minimizes J (paper eq. 5) over the free control points of a uniform cubic
// B-spline with NLopt LD_LBFGS and an analytic gradient, then checks the dynamic limits and
// reallocates time (stretches dt and refits) while they are violated.
#pragma once

#include <span>
#include <string>

#include "swarmplan/map/distance_field.h"
#include "swarmplan/optim/cost_options.h"
#include "swarmplan/traj/peer_trajectory.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::optim {

struct OptimizerOptions {
  CostOptions cost;
  /// NLopt maxeval per solve (objective + gradient evaluations; L-BFGS does ~1-2 per iteration).
  /// J_s is badly conditioned (third differences), so on typical problems L-BFGS keeps making
  /// small progress and this budget, not the tolerances, ends the solve (kMaxIterations, usable).
  int max_evaluations = 150;
  /// NLopt ftol_rel: stop when the cost changes by less than this fraction.
  double relative_tolerance = 1e-4;
  /// NLopt xtol_rel on the decision vector.
  double x_relative_tolerance = 1e-6;
  /// Length of L-BFGS's first (steepest-descent) step in metres of control-point motion, set by
  /// scaling the objective (NLopt's first step is -gradient, far too long for stiff penalties).
  double initial_step_m = 0.2;
  /// Stored L-BFGS corrections (NLopt vector storage; 0 = NLopt default).
  int lbfgs_memory = 6;
  /// Smoothness preconditioner: L-BFGS runs on y = L^T x, L L^T = J_s's Hessian (third
  /// differences of the control points) + mu I, so each step deforms the trajectory smoothly
  /// (the metric of CHOMP's covariant gradient; smoothness_preconditioner.h). The first step
  /// still moves the control points initial_step_m. 0: off (plain control points, as the paper).
  double smoothness_preconditioner_mu = 0.005;
  /// Accepted relative violation of v_max / a_max after the solve (0.05 = 5 %).
  double limit_tolerance = 0.05;
  /// Maximum number of time reallocations (stretch dt, refit, re-solve).
  int max_time_reallocations = 3;
  /// Extra stretch on top of the measured violation ratio (1.03 = 3 %) so one step suffices.
  double reallocation_safety_factor = 1.03;
  /// Keep the trajectory ending at rest: the last three control points move as one (needs >= 6
  /// control points; shorter splines keep their last points free).
  bool end_at_rest = true;
  /// End at rest at the goal: the last three control points are set to `goal` and held (needs
  /// >= 7 control points; shorter splines fall back to end_at_rest). J_t is then 0.
  bool end_fixed = false;
  /// Sampling step of the limit check, as a fraction of dt.
  double check_step_fraction = 0.1;
  /// Limits polish: a solve that ends above polish_tolerance of v_max / a_max (J_d is a soft
  /// hinge, and next to peers J_w and J_t outweigh it) is solved again from its result with λd
  /// times polish_feasibility_factor, for at most polish_max_evaluations (0: no polish).
  int polish_max_evaluations = 60;
  double polish_feasibility_factor = 20.0;
  double polish_tolerance = 0.03;
  /// J_w's margin in the polish (C = r_i + r_k + this; the solve's is cost.swarm_margin_m, 0.6):
  /// next to a peer J_w's soft margin, not the CHECK's hard separation (r_i + r_k + 0.1), is what
  /// the limits are traded against. <= 0: the solve's margin.
  double polish_swarm_margin_m = 0.4;
};

/// The optimizer section of a scenario: these rows and costParams().
const ParamTable<OptimizerOptions>& optimizerParams();

enum class OptimizeStatus {
  kSuccess,        ///< converged and within the limits
  kMaxIterations,  ///< evaluation budget exhausted; spline within the limits, usable
  kInfeasible,     ///< limits still violated after max_time_reallocations
  kDiverged,       ///< non-finite cost or control points
  kFailed,         ///< NLopt failure (invalid arguments, out of memory, generic failure)
};

[[nodiscard]] const char* toString(OptimizeStatus status);

struct OptimizeResult {
  OptimizeStatus status = OptimizeStatus::kFailed;
  /// Human-readable detail (NLopt result, limit violations, reallocations).
  std::string reason;
  /// The optimized spline (the initial one if the first solve diverged or failed).
  traj::UniformBspline spline;
  /// Weighted cost terms of `spline` and their total.
  CostBreakdown cost;
  /// Cost of the initial spline, for comparison.
  double initial_cost = 0.0;
  /// Objective evaluations over all solves.
  int evaluations = 0;
  /// NLopt solves (1 + number of reallocations that were re-solved).
  int solves = 0;
  int time_reallocations = 0;
  /// Product of all dt stretch factors (1 = no reallocation).
  double time_stretch = 1.0;
  /// Sampled maxima of the final spline.
  double max_velocity_mps = 0.0;
  double max_acceleration_mps2 = 0.0;

  /// Success or budget exhausted with the limits respected.
  [[nodiscard]] bool usable() const {
    return status == OptimizeStatus::kSuccess || status == OptimizeStatus::kMaxIterations;
  }
};

class BsplineOptimizer {
 public:
  explicit BsplineOptimizer(const OptimizerOptions& options = {});

  /// Optimizes `initial` (degree 3, >= 4 control points, t0 and dt kept). The first 3 control
  /// points encode the start state (p, v, a) and are fixed; the others are decision variables.
  /// field may be null (no obstacle term). Peers in absolute time. Never throws on solver
  /// trouble (reported in the status); throws UsageError on misuse.
  [[nodiscard]] OptimizeResult optimize(const traj::UniformBspline& initial,
                                        const map::DistanceField* field,
                                        std::span<const traj::PeerTrajectory> peers,
                                        const Vec3& goal) const;

  [[nodiscard]] const OptimizerOptions& options() const { return options_; }

  /// Number of leading control points held fixed by the start state.
  static constexpr int kFixedControlPoints = 3;

 private:
  OptimizerOptions options_;
};

}  // namespace swarmplan::optim
