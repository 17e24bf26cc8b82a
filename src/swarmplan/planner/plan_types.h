// The request and the answer of one replan of one drone (Planner::plan).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "swarmplan/common/types.h"
#include "swarmplan/traj/peer_trajectory.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::planner {

enum class PlanStatus {
  kSuccess,
  kStartInCollision,      ///< the start state is inside an (inflated) obstacle
  kGoalUnreachable,       ///< no free local goal near the requested one
  kNoPath,                ///< neither Topo-PRM nor A* found a path
  kOptimizationFailed,    ///< every candidate's optimization failed or stayed infeasible
  kCollidesWithObstacle,  ///< CHECK: the best trajectory comes too close to an obstacle
  kCollidesWithPeer,      ///< CHECK: the best trajectory comes too close to a peer
  kInvalidRequest,        ///< non-finite numbers or a bad request
};
const char* toString(PlanStatus status);

struct PlanRequest {
  traj::KinematicState start;  ///< state at start_time_s (point A on the committed trajectory)
  double start_time_s = 0.0;   ///< absolute time at which the new trajectory begins
  Vec3 local_goal = Vec3::Zero();
  std::vector<traj::PeerTrajectory> peers;  ///< other drones' stored trajectories (J_w, CHECK)
  std::uint64_t seed = 1;                   ///< front-end sampling seed of this replan
};

/// What happened to one topological candidate.
struct CandidateOutcome {
  Path path;                     ///< the front-end path
  bool pruned_by_peers = false;  ///< dropped by Algorithm 1 (Pure)
  bool optimized = false;
  bool feasible = false;  ///< within v_max/a_max (+5%) and clearances after optimization
  double cost = 0.0;      ///< final J (eq. 5)
  std::string note;       ///< optimizer status / why it was rejected
  double optimize_ms = 0.0;
  int evaluations = 0;  ///< optimizer evaluations, summed over the slower retries
  traj::UniformBspline trajectory;
};

/// Wall-clock breakdown, filled only when the planner is given a clock (it has none of its own).
struct PlanTiming {
  double frontend_ms = 0.0;  ///< Topo-PRM (+ A* fallback)
  double prune_ms = 0.0;     ///< Algorithm 1 against peers
  double optimize_ms = 0.0;  ///< all candidate optimizations
  double check_ms = 0.0;     ///< CHECK of the chosen trajectory
  double total_ms = 0.0;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kInvalidRequest;
  std::string reason;
  traj::UniformBspline trajectory;  ///< valid when status == kSuccess; ends at rest
  std::vector<CandidateOutcome> candidates;
  int chosen = -1;  ///< index into candidates
  bool used_astar = false;
  int topo_paths = 0;
  PlanTiming timing;
  [[nodiscard]] bool ok() const { return status == PlanStatus::kSuccess; }
};

/// Anything that plans one drone's next trajectory (the real Planner, or a test double).
class TrajectoryPlanner {
 public:
  virtual ~TrajectoryPlanner() = default;
  virtual PlanResult plan(const PlanRequest& request) = 0;
};

}  // namespace swarmplan::planner
