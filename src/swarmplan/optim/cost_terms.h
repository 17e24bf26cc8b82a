// The individual terms of the back-end objective (paper eq. 5-7), each returning its value and
// adding its analytic gradient with respect to the control points.
//
// Conventions shared by every term:
//   - q is the 3 x n control-point matrix of a uniform cubic B-spline;
//   - the return value is the unweighted term J_x;
//   - when grad is not null (it must be 3 x n), scale·∂J_x/∂q is ADDED to it, so the caller
//     passes its λ as scale and accumulates all terms into one gradient.
// Every hinge is quadratic (h(x) = x^2 for x > 0), so values and gradients are continuous.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "swarmplan/map/distance_field.h"
#include "swarmplan/optim/cost_options.h"
#include "swarmplan/traj/peer_trajectory.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::optim {

/// J_s = Σ_i ||q_{i+3} - 3 q_{i+2} + 3 q_{i+1} - q_i||^2 (jerk control points up to dt^3).
double smoothnessCost(const Eigen::Matrix3Xd& q, double scale, Eigen::Matrix3Xd* grad);

/// J_c = Σ_x max(0, d_safe - d(x))^2 over the control points x = q_i and, when
/// options.obstacle_samples_per_segment > 0, that many interior samples per segment (their
/// gradient is distributed to the control points by the basis weights). d from the field.
double obstacleCost(const traj::UniformBspline& spline, const map::DistanceField& field,
                    const CostOptions& options, double scale, Eigen::Matrix3Xd* grad);

/// J_d = Σ_i max(0, ||v_i|| - v_max)^2 + Σ_i max(0, ||a_i|| - a_max)^2 with
/// v_i = (q_{i+1} - q_i)/dt and a_i = (q_{i+2} - 2 q_{i+1} + q_i)/dt^2. Norm-based (rotation
/// invariant, matches UniformBspline::maxVelocity); the gradient is continuous (zero at the
/// limit) and grows only linearly with the excess, unlike (||v||^2 - v_max^2)^2 whose quartic
/// growth gives L-BFGS badly scaled first steps. Units (m/s)^2 and (m/s^2)^2.
double feasibilityCost(const Eigen::Matrix3Xd& q, double dt_s, const CostOptions& options,
                       double scale, Eigen::Matrix3Xd* grad);

/// J_w (eq. 6-7): Σ_k Σ_j h · max(0, -d_k(t_j))^2, d_k(t) = ||E^{1/2}(p_k(t) - p(t))|| - C_k,
/// at t_j = t0 + j·h, h = dt / swarm_samples_per_segment, j = 0..(segments·samples) (rectangle
/// rule for the integral over the own trajectory's span). Peers are evaluated in absolute time
/// and are at rest at their end points beyond their span. C_k = options.swarmClearance(radius_k).
double swarmCost(const traj::UniformBspline& spline, std::span<const traj::PeerTrajectory> peers,
                 const CostOptions& options, double scale, Eigen::Matrix3Xd* grad);

/// The sample grid of J_w for one timing (t0, dt, number of control points): own basis weights,
/// peer positions and C per peer. It does not depend on the control points, so the optimizer
/// builds it once per solve instead of once per evaluation.
struct SwarmSamples {
  double t0_s = 0.0;
  double dt_s = 0.0;
  int num_control_points = 0;
  /// Sample spacing h (the integration weight).
  double h_s = 0.0;
  int num_peers = 0;
  std::vector<int> segment;
  std::vector<traj::UniformBspline::Weights> weights;
  /// peer_positions[j * num_peers + k] = p_k(t_j).
  std::vector<Vec3> peer_positions;
  /// C of each peer.
  std::vector<double> clearance_m;
  /// Runs of consecutive samples in one own segment: run r holds the samples
  /// run_begin[r] .. run_begin[r + 1] - 1 (run_begin has one entry more than there are runs).
  std::vector<int> run_begin;
  /// peer_box_lo/hi[r * num_peers + k]: the box of peer k's sample positions in run r, in
  /// E^{1/2}-scaled coordinates (z times 1/sqrt(c)). J_w skips a run for a peer when that box is
  /// farther than C_k from the box of the own segment's control points (scaled alike).
  std::vector<Vec3> peer_box_lo;
  std::vector<Vec3> peer_box_hi;

  /// True when built for the timing of `spline`.
  [[nodiscard]] bool matches(const traj::UniformBspline& spline) const;
};

/// Where the relaxed C_k are measured from: the plan's start position (fixed during a solve)
/// and its local goal.
struct SwarmAnchors {
  Vec3 start = Vec3::Zero();
  Vec3 goal = Vec3::Zero();
};

/// C_k of a peer of radius peer_radius_m (options.swarm_relax): min(C, e_start - ε,
/// max(hard, e_goal - ε)), at least the touching distance, with e_start the ellipsoidal distance
/// from anchors.start to the peer at the start time and e_goal from anchors.goal to the peer's
/// end point.
double relaxedSwarmClearance(const CostOptions& options, double peer_radius_m, double e_start_m,
                             double e_goal_m);

/// The grid for `spline`'s timing; with anchors (and options.swarm_relax) each C_k is relaxed
/// by relaxedSwarmClearance, else C_k = options.swarmClearance.
SwarmSamples prepareSwarmSamples(const traj::UniformBspline& spline,
                                 std::span<const traj::PeerTrajectory> peers,
                                 const CostOptions& options, const SwarmAnchors* anchors = nullptr);

/// The (run, peer) pairs of a grid that can have J_w cost while the control points stay within
/// margin_m (E^{1/2} metric, per control point) of q_ref; swarmCost skips the others, whose cost
/// is zero there, and rebuilds the list when the control points have moved farther. An
/// optimizer's evaluations move them little, so one list serves many evaluations.
struct SwarmCandidates {
  double margin_m = 0.3;
  Eigen::Matrix3Xd q_ref;
  /// Run r's peers are peers[run_begin[r] .. run_begin[r + 1] - 1].
  std::vector<int> run_begin;
  std::vector<int> peers;
  /// How often the list was built.
  int rebuilds = 0;
};

/// J_w from a prepared grid (samples.matches(spline) must hold; throws UsageError otherwise).
/// With candidates (built for this grid), only their pairs are visited: the same value and
/// gradient, bit for bit.
double swarmCost(const traj::UniformBspline& spline, const SwarmSamples& samples,
                 const CostOptions& options, double scale, Eigen::Matrix3Xd* grad,
                 SwarmCandidates* candidates = nullptr);

/// J_t = ||p(t_end) - goal||^2 with p(t_end) = (q_{n-3} + 4 q_{n-2} + q_{n-1}) / 6.
double terminalCost(const traj::UniformBspline& spline, const Vec3& goal, double scale,
                    Eigen::Matrix3Xd* grad);

/// J_b = Σ_i Σ_axis max(0, lo - q)^2 + max(0, q - hi)^2 with lo/hi the map bounds shrunk by
/// options.bounds_margin_m. Zero when !options.use_bounds.
double boundsCost(const Eigen::Matrix3Xd& q, const CostOptions& options, double scale,
                  Eigen::Matrix3Xd* grad);

}  // namespace swarmplan::optim
