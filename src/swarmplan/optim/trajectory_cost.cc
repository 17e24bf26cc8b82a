#include "swarmplan/optim/trajectory_cost.h"

#include "swarmplan/common/check.h"
#include "swarmplan/optim/cost_terms.h"

namespace swarmplan::optim {

TrajectoryCost::TrajectoryCost(const CostOptions& options, const map::DistanceField* field,
                               std::span<const traj::PeerTrajectory> peers, const Vec3& goal)
    : options_(options), field_(field), peers_(peers), goal_(goal) {
  SP_CHECK(goal.allFinite(), "goal is not finite");
  SP_CHECK(options.v_max_mps > 0.0 && options.a_max_mps2 > 0.0,
           "limits v_max_mps = {}, a_max_mps2 = {} must be positive", options.v_max_mps,
           options.a_max_mps2);
}

void TrajectoryCost::prepare(const traj::UniformBspline& spline) {
  const SwarmAnchors anchors{spline.position(spline.startTime()), goal_};
  swarm_samples_ = prepareSwarmSamples(spline, peers_, options_, &anchors);
  swarm_candidates_ = SwarmCandidates{};
}

double TrajectoryCost::evaluate(const traj::UniformBspline& spline, Eigen::Matrix3Xd* grad,
                                CostBreakdown* breakdown) const {
  const Eigen::Matrix3Xd& q = spline.controlPoints();
  if (grad != nullptr) grad->setZero(3, q.cols());
  CostBreakdown b;
  const CostOptions& o = options_;
  if (o.lambda_smooth != 0.0) b.smooth = o.lambda_smooth * smoothnessCost(q, o.lambda_smooth, grad);
  if (field_ != nullptr && o.lambda_obstacle != 0.0) {
    b.obstacle = o.lambda_obstacle * obstacleCost(spline, *field_, o, o.lambda_obstacle, grad);
  }
  if (o.lambda_feasibility != 0.0) {
    b.feasibility =
        o.lambda_feasibility * feasibilityCost(q, spline.knotSpan(), o, o.lambda_feasibility, grad);
  }
  if (!peers_.empty() && o.lambda_swarm != 0.0) {
    b.swarm = o.lambda_swarm *
              (swarm_samples_.matches(spline)
                   ? swarmCost(spline, swarm_samples_, o, o.lambda_swarm, grad, &swarm_candidates_)
                   : swarmCost(spline, peers_, o, o.lambda_swarm, grad));
  }
  if (o.lambda_terminal != 0.0) {
    b.terminal = o.lambda_terminal * terminalCost(spline, goal_, o.lambda_terminal, grad);
  }
  if (o.use_bounds && o.lambda_bounds != 0.0) {
    b.bounds = o.lambda_bounds * boundsCost(q, o, o.lambda_bounds, grad);
  }
  b.total = b.smooth + b.obstacle + b.feasibility + b.swarm + b.terminal + b.bounds;
  if (breakdown != nullptr) *breakdown = b;
  return b.total;
}

}  // namespace swarmplan::optim
