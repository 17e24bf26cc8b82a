// The full objective of paper eq. (5) plus terminal and bounds terms, for one agent's spline.
#pragma once

#include <Eigen/Core>
#include <span>

#include "swarmplan/map/distance_field.h"
#include "swarmplan/optim/cost_options.h"
#include "swarmplan/optim/cost_terms.h"
#include "swarmplan/traj/peer_trajectory.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::optim {

/// J = λs J_s + λc J_c + λd J_d + λw J_w + λt J_t + λb J_b. Holds non-owning references: the
/// field (may be null: no J_c) and the peers must outlive the TrajectoryCost.
class TrajectoryCost {
 public:
  TrajectoryCost(const CostOptions& options, const map::DistanceField* field,
                 std::span<const traj::PeerTrajectory> peers, const Vec3& goal);

  /// Total cost; when grad is not null it is resized to 3 x n and set to ∂J/∂q. When breakdown
  /// is not null it receives the weighted terms.
  double evaluate(const traj::UniformBspline& spline, Eigen::Matrix3Xd* grad,
                  CostBreakdown* breakdown = nullptr) const;

  /// Precomputes the J_w sample grid for the timing (t0, dt, n) of `spline`. Optional: evaluate
  /// gives the same values without it, just slower (it then builds the grid per call).
  void prepare(const traj::UniformBspline& spline);

  [[nodiscard]] const CostOptions& options() const { return options_; }

 private:
  CostOptions options_;
  const map::DistanceField* field_;
  std::span<const traj::PeerTrajectory> peers_;
  Vec3 goal_;
  SwarmSamples swarm_samples_;
  /// J_w's candidate pairs for swarm_samples_ (a cache: evaluate stays logically const).
  mutable SwarmCandidates swarm_candidates_;
};

}  // namespace swarmplan::optim
