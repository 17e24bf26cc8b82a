// The parameter tables of the optimizer's options (cost_options.h, bspline_optimizer.h).
#include "swarmplan/optim/bspline_optimizer.h"
#include "swarmplan/optim/cost_options.h"

namespace swarmplan::optim {

const ParamTable<CostOptions>& costParams() {
  static const ParamTable<CostOptions> t = [] {
    using C = CostOptions;
    ParamTable<C> p;
    p.number("lambda_smooth", &C::lambda_smooth, 0, 1e6, "", "λs: weight of J_s (smoothness)");
    p.number("lambda_obstacle", &C::lambda_obstacle, 0, 1e6, "", "λc: weight of J_c (obstacles)");
    p.number("lambda_feasibility", &C::lambda_feasibility, 0, 1e6, "",
             "λd: weight of J_d (velocity and acceleration limits)");
    p.number("lambda_swarm", &C::lambda_swarm, 0, 1e6, "", "λw: weight of J_w (peers, eq. 6-7)");
    p.number("lambda_terminal", &C::lambda_terminal, 0, 1e6, "",
             "λt: weight of J_t (end towards the local goal)");
    p.number("lambda_bounds", &C::lambda_bounds, 0, 1e6, "", "λb: weight of J_b (map bounds)");
    p.number("obstacle_safe_distance_m", &C::safe_distance_m, 0, 10, "m",
             "J_c: distance from the obstacle surface below which J_c pays");
    p.number("swarm_margin_m", &C::swarm_margin_m, 0, 10, "m",
             "J_w: C = own radius + peer radius + this");
    p.onOff("swarm_relax", &C::swarm_relax,
            "J_w: a peer already closer than C at the start (or resting near the local goal) "
            "gets its distance then as threshold; off: the paper's constant C");
    return p;
  }();
  return t;
}

const ParamTable<OptimizerOptions>& optimizerParams() {
  static const ParamTable<OptimizerOptions> t = [] {
    using O = OptimizerOptions;
    ParamTable<O> p;
    p.integer("max_evaluations", &O::max_evaluations, 10, 100000,
              "NLopt evaluations of one solve (L-BFGS)");
    p.number("relative_tolerance", &O::relative_tolerance, 1e-12, 0.1, "",
             "NLopt ftol_rel of one solve");
    p.number("smoothness_preconditioner_mu", &O::smoothness_preconditioner_mu, 0, 1000, "",
             "μ of J_s's metric (A + μI) for the solve steps that use it; 0: every solve plain. "
             "With perception on and the key absent: 0");
    p.number("polish_swarm_margin_m", &O::polish_swarm_margin_m, 0, 10, "m",
             "J_w's margin in the limits polish (0: swarm_margin_m)");
    p.include(costParams(), &O::cost);
    return p;
  }();
  return t;
}

}  // namespace swarmplan::optim
