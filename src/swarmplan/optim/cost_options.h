// Weights and parameters of the back-end objective, paper eq. (5):
//   J = λs·J_s + λc·J_c + λd·J_d + λw·J_w + λt·J_t + λb·J_b
// J_t (terminal, toward the local goal) and J_b (soft map bounds) are additions to the paper.
#pragma once

#include "swarmplan/common/params.h"
#include "swarmplan/common/types.h"

namespace swarmplan::optim {

struct CostOptions {
  /// λs: J_s smoothness (squared third differences of control points).
  double lambda_smooth = 1.0;
  /// λc: J_c obstacle (quadratic hinge on ESDF distance below safe_distance_m).
  double lambda_obstacle = 100.0;
  /// λd: J_d feasibility (hinge on velocity / acceleration control points).
  double lambda_feasibility = 50.0;
  /// λw: J_w swarm (paper eq. 6-7, ellipsoidal distance to peers below C).
  double lambda_swarm = 1000.0;
  /// λt: terminal cost ||p(t_end) - goal||^2.
  double lambda_terminal = 10.0;
  /// λb: soft map bounds (only when use_bounds).
  double lambda_bounds = 1000.0;

  /// J_c: required distance from the ESDF surface, metres (drone radius + margin).
  double safe_distance_m = 0.5;
  /// J_c: extra trajectory samples per segment besides the control points (0 = control points).
  int obstacle_samples_per_segment = 0;

  /// J_d limits.
  double v_max_mps = 2.0;
  double a_max_mps2 = 2.0;

  /// J_w: own body radius, metres.
  double own_radius_m = 0.2;
  /// J_w: C = own_radius_m + peer radius + swarm_margin_m unless swarm_clearance_m > 0.
  double swarm_margin_m = 0.6;
  /// J_w: fixed clearance threshold C in metres; <= 0 selects the radius-based default above.
  double swarm_clearance_m = 0.0;
  /// J_w: E = diag(1, 1, 1/c); the zero set of d is an ellipsoid with horizontal semi-axis C and
  /// vertical semi-axis sqrt(c)·C. c = 4: twice as tall as wide (EGO-Swarm).
  double ellipsoid_c = 4.0;
  /// J_w: samples per knot span for the time integral of eq. (6).
  int swarm_samples_per_segment = 3;
  /// J_w relaxation (docs/design.md, "Liveness"): a peer already closer than C at the start of
  /// the plan gets C_k = its distance then (minus swarm_relax_epsilon_m), and a peer resting
  /// closer than C to the local goal gets C_k = that distance, never below the hard separation
  /// own_radius_m + peer radius + swarm_hard_margin_m. Off: C_k = C (the paper).
  bool swarm_relax = true;
  double swarm_hard_margin_m = 0.1;  ///< the CHECK's margin (planner.safety_margin_m)
  double swarm_relax_epsilon_m = 0.05;

  /// J_b: keep control points inside [bounds_min_m + margin, bounds_max_m - margin] per axis.
  bool use_bounds = false;
  Vec3 bounds_min_m = Vec3::Constant(-1e9);
  Vec3 bounds_max_m = Vec3::Constant(1e9);
  double bounds_margin_m = 0.2;

  /// C of eq. (7) against a peer of the given radius.
  [[nodiscard]] double swarmClearance(double peer_radius_m) const {
    return swarm_clearance_m > 0.0 ? swarm_clearance_m
                                   : own_radius_m + peer_radius_m + swarm_margin_m;
  }
};

/// The keys of CostOptions in the scenario's optimizer section (the vehicle's limits and radius
/// come from the vehicle section).
const ParamTable<CostOptions>& costParams();

/// Weighted contributions λ·J of each term and their sum.
struct CostBreakdown {
  double smooth = 0.0;
  double obstacle = 0.0;
  double feasibility = 0.0;
  double swarm = 0.0;
  double terminal = 0.0;
  double bounds = 0.0;
  double total = 0.0;
};

}  // namespace swarmplan::optim
