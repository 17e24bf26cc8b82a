#include "swarmplan/optim/bspline_optimizer.h"

#include <fmt/format.h>

#include <cmath>
#include <new>
#include <nlopt.hpp>
#include <optional>
#include <stdexcept>
#include <vector>

#include "swarmplan/common/check.h"
#include "swarmplan/optim/smoothness_preconditioner.h"
#include "swarmplan/optim/trajectory_checks.h"
#include "swarmplan/optim/trajectory_cost.h"

namespace swarmplan::optim {
namespace {

using traj::KinematicState;
using traj::UniformBspline;

enum class SolveStatus { kConverged, kMaxEvaluations, kDiverged, kFailed };

struct SolveOutcome {
  SolveStatus status = SolveStatus::kFailed;
  std::string detail;
  int evaluations = 0;
};

/// State shared with the NLopt callback (no allocation per evaluation).
struct CallbackData {
  const TrajectoryCost* cost = nullptr;
  UniformBspline* spline = nullptr;  // workspace, its free control points are overwritten
  Eigen::Matrix3Xd q;
  Eigen::Matrix3Xd grad;
  nlopt::opt* opt = nullptr;
  /// NLopt sees J / objective_scale (sets the length of L-BFGS's first, steepest-descent step).
  double objective_scale = 1.0;
  int evaluations = 0;
  bool non_finite = false;
  /// End at rest: the last three control points are one decision variable (q_{N-2} = q_{N-1} =
  /// q_N gives zero end velocity and acceleration).
  bool tie_end = false;
  /// NLopt's variables are y = L^T x (SmoothnessPreconditioner); null: the control points.
  const SmoothnessPreconditioner* precond = nullptr;
  std::vector<double> x;  ///< control-point workspace for y -> x
};

/// OptimizerOptions::end_fixed applies: the spline is long enough to hold its last three control
/// points and keep one decision column.
bool holdsEnd(const OptimizerOptions& options, int num_control_points) {
  return options.end_fixed && num_control_points >= BsplineOptimizer::kFixedControlPoints + 4;
}

/// Decision vector -> free control points (columns kFixed.. of q; with a fixed end the last
/// three stay as they are).
void unpack(const double* x, Eigen::Index vars, bool tie_end, Eigen::Matrix3Xd* q) {
  const Eigen::Index n = q->cols();
  const Eigen::Map<const Eigen::Matrix3Xd> xv(x, 3, vars);
  q->middleCols(BsplineOptimizer::kFixedControlPoints, vars) = xv;
  if (tie_end) {
    q->col(n - 2) = xv.col(vars - 1);
    q->col(n - 1) = xv.col(vars - 1);
  }
}

/// Gradient w.r.t. q -> gradient w.r.t. the decision vector (tied columns summed).
void packGradient(const Eigen::Matrix3Xd& grad, Eigen::Index vars, bool tie_end, double scale,
                  double* g) {
  const Eigen::Index n = grad.cols();
  Eigen::Map<Eigen::Matrix3Xd> gv(g, 3, vars);
  gv = scale * grad.middleCols(BsplineOptimizer::kFixedControlPoints, vars);
  if (tie_end) gv.col(vars - 1) += scale * (grad.col(n - 2) + grad.col(n - 1));
}

double objective(unsigned n, const double* x, double* g, void* raw) {
  auto* d = static_cast<CallbackData*>(raw);
  ++d->evaluations;
  const Eigen::Index vars = static_cast<Eigen::Index>(n / 3);
  if (d->precond != nullptr) {
    d->precond->toControlSpace(x, d->x.data());
    x = d->x.data();
  }
  unpack(x, vars, d->tie_end, &d->q);
  d->spline->setControlPoints(d->q);
  const double f = d->cost->evaluate(*d->spline, g != nullptr ? &d->grad : nullptr);
  if (!std::isfinite(f) || (g != nullptr && !d->grad.allFinite())) {
    d->non_finite = true;
    d->opt->force_stop();
    return HUGE_VAL;
  }
  const double inv_scale = 1.0 / d->objective_scale;
  if (g != nullptr) {
    packGradient(d->grad, vars, d->tie_end, inv_scale, g);
    if (d->precond != nullptr) d->precond->toSolveGradient(g);
  }
  return f * inv_scale;
}

const char* nloptResultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "ftol reached";
    case nlopt::XTOL_REACHED:
      return "xtol reached";
    case nlopt::MAXEVAL_REACHED:
      return "maxeval reached";
    case nlopt::MAXTIME_REACHED:
      return "maxtime reached";
    default:
      return "failure";
  }
}

/// One L-BFGS solve over the free control points of *spline (modified in place to the result).
SolveOutcome solve(TrajectoryCost& cost, const OptimizerOptions& options, UniformBspline* spline) {
  cost.prepare(*spline);
  constexpr int kFixed = BsplineOptimizer::kFixedControlPoints;
  SolveOutcome out;
  const int n = spline->numControlPoints();
  const bool fix_end = holdsEnd(options, n);
  const bool tie_end = !fix_end && options.end_at_rest && n >= kFixed + 3;
  const int free_cols = n - kFixed;
  const int vars = fix_end ? free_cols - 3 : tie_end ? free_cols - 2 : free_cols;
  const auto dim = static_cast<unsigned>(3 * vars);
  CallbackData data;
  data.cost = &cost;
  data.spline = spline;
  data.tie_end = tie_end;
  data.q = spline->controlPoints();
  if (tie_end) {
    data.q.col(n - 2) = data.q.col(n - 3);
    data.q.col(n - 1) = data.q.col(n - 3);
    spline->setControlPoints(data.q);
  }
  data.grad.setZero(3, n);
  std::vector<double> x(dim);
  Eigen::Map<Eigen::Matrix3Xd>(x.data(), 3, vars) = data.q.middleCols(kFixed, vars);
  std::optional<SmoothnessPreconditioner> precond;
  if (options.smoothness_preconditioner_mu > 0.0) {
    precond.emplace(n, kFixed, vars, tie_end, options.smoothness_preconditioner_mu);
    if (precond->ok()) {
      data.precond = &*precond;
      data.x.resize(dim);
      precond->toSolveSpace(x.data());
    }
  }
  // NLopt's L-BFGS starts with the step -g: scale J so that this step is initial_step_m long.
  // L-BFGS is scale invariant afterwards and ftol_rel is relative, so only that step changes.
  cost.evaluate(*spline, &data.grad);
  ++data.evaluations;
  std::vector<double> g0v(dim);
  packGradient(data.grad, vars, tie_end, 1.0, g0v.data());
  if (data.precond != nullptr) {
    // The first step -g_y moves the control points by -L^{-T} g_y = -A^{-1} g_x: that one is
    // scaled to initial_step_m.
    data.precond->toSolveGradient(g0v.data());
    data.precond->toControlSpace(g0v.data(), data.x.data());
    g0v = data.x;
  }
  const double g0 = Eigen::Map<const Eigen::VectorXd>(g0v.data(), dim).norm();
  if (std::isfinite(g0) && g0 > options.initial_step_m) {
    data.objective_scale = g0 / options.initial_step_m;
  }
  double f = 0.0;
  try {
    nlopt::opt opt(nlopt::LD_LBFGS, dim);
    data.opt = &opt;
    opt.set_min_objective(objective, &data);
    opt.set_maxeval(options.max_evaluations);
    opt.set_ftol_rel(options.relative_tolerance);
    opt.set_xtol_rel(options.x_relative_tolerance);
    if (options.lbfgs_memory > 0) opt.set_vector_storage(options.lbfgs_memory);
    const nlopt::result r = opt.optimize(x, f);
    out.status =
        r == nlopt::MAXEVAL_REACHED ? SolveStatus::kMaxEvaluations : SolveStatus::kConverged;
    out.detail = nloptResultName(r);
  } catch (const nlopt::roundoff_limited&) {
    // L-BFGS often stops here close to the optimum; x holds the best point found.
    out.status = SolveStatus::kConverged;
    out.detail = "roundoff limited (accepted)";
  } catch (const nlopt::forced_stop&) {
    out.status = data.non_finite ? SolveStatus::kDiverged : SolveStatus::kFailed;
    out.detail = data.non_finite ? "non-finite cost or gradient" : "forced stop";
  } catch (const std::bad_alloc&) {
    out.status = SolveStatus::kFailed;
    out.detail = "out of memory";
  } catch (const std::exception& e) {
    out.status = SolveStatus::kFailed;
    out.detail = fmt::format("nlopt: {}", e.what());
  }
  out.evaluations = data.evaluations;
  if (out.status == SolveStatus::kConverged || out.status == SolveStatus::kMaxEvaluations) {
    Eigen::Matrix3Xd q = data.q;
    if (data.precond != nullptr) {
      data.precond->toControlSpace(x.data(), data.x.data());
      x = data.x;
    }
    unpack(x.data(), vars, tie_end, &q);
    f *= data.objective_scale;
    if (!q.allFinite() || !std::isfinite(f)) {
      out.status = SolveStatus::kDiverged;
      out.detail = "non-finite result";
      return out;
    }
    spline->setControlPoints(q);
  }
  return out;
}

/// First three control points of a uniform cubic with start state s at knot span dt.
void imposeStartState(const KinematicState& s, UniformBspline* spline) {
  const double dt = spline->knotSpan();
  Eigen::Matrix3Xd q = spline->controlPoints();
  q.col(0) = s.pos_m - s.vel_mps * dt + s.acc_mps2 * dt * dt / 3.0;
  q.col(1) = s.pos_m - s.acc_mps2 * dt * dt / 6.0;
  q.col(2) = s.pos_m + s.vel_mps * dt + s.acc_mps2 * dt * dt / 3.0;
  spline->setControlPoints(q);
}

/// Time reallocation: the same geometric path flown `factor` times slower. Refits the positions
/// at the knots with the start state kept and the end state slowed down; short splines (< 6
/// control points) are stretched and get their start state re-imposed instead.
UniformBspline reallocate(const UniformBspline& s, double factor, const KinematicState& start) {
  if (s.numControlPoints() >= 6) {
    std::vector<Vec3> samples;
    samples.reserve(static_cast<size_t>(s.numSegments()) + 1);
    for (int k = 0; k <= s.numSegments(); ++k) {
      samples.push_back(s.position(s.startTime() + k * s.knotSpan()));
    }
    const double te = s.endTime();
    const KinematicState end{s.position(te), s.velocity(te) / factor,
                             s.acceleration(te) / (factor * factor)};
    return UniformBspline::fit(samples, s.startTime(), s.knotSpan() * factor, start, end);
  }
  UniformBspline stretched = s;
  stretched.stretchTime(factor);
  imposeStartState(start, &stretched);
  return stretched;
}

/// The limits polish (OptimizerOptions::polish_*): re-solves *spline with a stiffer J_d when its
/// sampled limits `before` exceed v_max / a_max by more than polish_tolerance; keeps the old
/// spline if that solve fails. Returns the evaluations spent (0: no polish).
int polishLimits(const OptimizerOptions& options, const map::DistanceField* field,
                 std::span<const traj::PeerTrajectory> peers, const Vec3& goal,
                 const LimitsReport& before, UniformBspline* spline) {
  const CostOptions& co = options.cost;
  if (options.polish_max_evaluations <= 0) return 0;
  const double within = 1.0 + options.polish_tolerance;
  if (before.max_velocity_mps <= within * co.v_max_mps &&
      before.max_acceleration_mps2 <= within * co.a_max_mps2) {
    return 0;
  }
  OptimizerOptions stiff = options;
  stiff.cost.lambda_feasibility *= options.polish_feasibility_factor;
  stiff.cost.lambda_swarm *= options.polish_feasibility_factor;  // keeps the peers as they were
  if (options.polish_swarm_margin_m > 0.0)
    stiff.cost.swarm_margin_m = options.polish_swarm_margin_m;
  // The stiff hinge aims inside the limits: a soft hinge's minimum lies just above its corner.
  stiff.cost.v_max_mps *= 1.0 - options.polish_tolerance;
  stiff.cost.a_max_mps2 *= 1.0 - options.polish_tolerance;
  stiff.initial_step_m = 0.1 * options.initial_step_m;  // a small first step from a near optimum
  stiff.max_evaluations = options.polish_max_evaluations;
  TrajectoryCost cost(stiff.cost, field, peers, goal);
  UniformBspline polished = *spline;
  const SolveOutcome so = solve(cost, stiff, &polished);
  if (so.status == SolveStatus::kConverged || so.status == SolveStatus::kMaxEvaluations) {
    *spline = polished;
  }
  return so.evaluations;
}

}  // namespace

const char* toString(OptimizeStatus status) {
  switch (status) {
    case OptimizeStatus::kSuccess:
      return "success";
    case OptimizeStatus::kMaxIterations:
      return "max iterations";
    case OptimizeStatus::kInfeasible:
      return "infeasible";
    case OptimizeStatus::kDiverged:
      return "diverged";
    case OptimizeStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

BsplineOptimizer::BsplineOptimizer(const OptimizerOptions& options) : options_(options) {
  SP_CHECK(options.max_evaluations > 0, "max_evaluations = {} must be positive",
           options.max_evaluations);
  SP_CHECK(options.initial_step_m > 0.0, "initial_step_m = {} must be positive",
           options.initial_step_m);
  SP_CHECK(options.max_time_reallocations >= 0, "max_time_reallocations = {} must be >= 0",
           options.max_time_reallocations);
  SP_CHECK(options.limit_tolerance >= 0.0, "limit_tolerance = {} must be >= 0",
           options.limit_tolerance);
  SP_CHECK(options.reallocation_safety_factor >= 1.0,
           "reallocation_safety_factor = {} must be >= 1", options.reallocation_safety_factor);
  SP_CHECK(options.check_step_fraction > 0.0 && options.check_step_fraction <= 1.0,
           "check_step_fraction = {} must be in (0, 1]", options.check_step_fraction);
  SP_CHECK(options.cost.v_max_mps > 0.0 && options.cost.a_max_mps2 > 0.0,
           "limits v_max_mps = {}, a_max_mps2 = {} must be positive", options.cost.v_max_mps,
           options.cost.a_max_mps2);
}

OptimizeResult BsplineOptimizer::optimize(const UniformBspline& initial,
                                          const map::DistanceField* field,
                                          std::span<const traj::PeerTrajectory> peers,
                                          const Vec3& goal) const {
  SP_CHECK(!initial.empty() && initial.degree() == 3, "optimize needs a cubic spline (degree {})",
           initial.degree());
  SP_CHECK(initial.numControlPoints() > kFixedControlPoints,
           "optimize needs more than {} control points, got {}", kFixedControlPoints,
           initial.numControlPoints());
  SP_CHECK(initial.controlPoints().allFinite(), "initial control points are not finite");
  const CostOptions& co = options_.cost;
  TrajectoryCost cost(co, field, peers, goal);
  const double t0 = initial.startTime();
  const KinematicState start{initial.position(t0), initial.velocity(t0), initial.acceleration(t0)};

  OptimizeResult result;
  result.initial_cost = cost.evaluate(initial, nullptr);
  result.spline = initial;
  UniformBspline current = initial;
  if (holdsEnd(options_, current.numControlPoints())) {
    Eigen::Matrix3Xd q = current.controlPoints();
    q.rightCols(3).colwise() = goal;
    current.setControlPoints(q);
  }
  std::string history;
  for (int attempt = 0;; ++attempt) {
    const SolveOutcome so = solve(cost, options_, &current);
    ++result.solves;
    result.evaluations += so.evaluations;
    if (so.status == SolveStatus::kDiverged || so.status == SolveStatus::kFailed) {
      result.status =
          so.status == SolveStatus::kDiverged ? OptimizeStatus::kDiverged : OptimizeStatus::kFailed;
      result.reason = fmt::format("solve {}: {}{}", attempt + 1, so.detail, history);
      break;  // result.spline keeps the last good spline
    }
    const auto sampledLimits = [&] {
      return checkLimits(current, co.v_max_mps, co.a_max_mps2, options_.limit_tolerance,
                         options_.check_step_fraction * current.knotSpan());
    };
    LimitsReport limits = sampledLimits();
    if (const int polish = polishLimits(options_, field, peers, goal, limits, &current)) {
      result.evaluations += polish;
      limits = sampledLimits();
    }
    result.spline = current;
    result.max_velocity_mps = limits.max_velocity_mps;
    result.max_acceleration_mps2 = limits.max_acceleration_mps2;
    if (limits.ok) {
      result.status = so.status == SolveStatus::kMaxEvaluations ? OptimizeStatus::kMaxIterations
                                                                : OptimizeStatus::kSuccess;
      result.reason = fmt::format("nlopt: {}{}", so.detail, history);
      break;
    }
    const std::string violation =
        fmt::format("v {:.3f}/{:.3f} m/s, a {:.3f}/{:.3f} m/s^2", limits.max_velocity_mps,
                    co.v_max_mps, limits.max_acceleration_mps2, co.a_max_mps2);
    if (attempt >= options_.max_time_reallocations) {
      result.status = OptimizeStatus::kInfeasible;
      result.reason = fmt::format("limits violated after {} time reallocations: {}{}", attempt,
                                  violation, history);
      break;
    }
    const double ratio = std::max({limits.max_velocity_mps / co.v_max_mps,
                                   std::sqrt(limits.max_acceleration_mps2 / co.a_max_mps2), 1.0});
    const double factor = ratio * options_.reallocation_safety_factor;
    history += fmt::format("; reallocation {}: {} -> dt x{:.3f}", attempt + 1, violation, factor);
    current = reallocate(current, factor, start);
    ++result.time_reallocations;
    result.time_stretch *= factor;
  }
  cost.evaluate(result.spline, nullptr, &result.cost);
  if (result.status == OptimizeStatus::kDiverged || result.status == OptimizeStatus::kFailed) {
    const LimitsReport limits =
        checkLimits(result.spline, co.v_max_mps, co.a_max_mps2, options_.limit_tolerance,
                    options_.check_step_fraction * result.spline.knotSpan());
    result.max_velocity_mps = limits.max_velocity_mps;
    result.max_acceleration_mps2 = limits.max_acceleration_mps2;
  }
  return result;
}

}  // namespace swarmplan::optim
