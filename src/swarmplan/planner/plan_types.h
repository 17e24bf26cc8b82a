// The request and the answer of one replan of one drone (Planner::plan).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "swarmplan/common/enum_names.h"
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
  /// The final goal: when set (and the planner's guide is on), the planner aims at the point
  /// of its route to this goal that lies at most horizon_m of route ahead (GuidePath) instead of
  /// local_goal; local_goal stays the fallback when no route exists.
  std::optional<Vec3> goal;
  double horizon_m = 7.0;
  /// Where the drone's committed trajectory comes to rest, when it has one: a waiting plan (source
  /// waiting) must stop nearer the goal than this by PlannerOptions::waiting_min_gain_m.
  std::optional<Vec3> committed_rest;
  /// The committed trajectory from start_time_s to where it comes to rest, sampled (empty: no
  /// committed way); the planner may keep it as a candidate (PlannerOptions::keep_committed_way).
  Path committed_way;
};

/// What happened to one topological candidate, one class per way it can end (the typed reason;
/// CandidateOutcome::note holds the human explanation with the numbers).
enum class CandidateVerdict {
  kFeasible,               ///< optimized and passed every CHECK
  kPrunedByPeers,          ///< dropped by Algorithm 1 (Pure) before optimization
  kSkippedEnoughFeasible,  ///< not optimized: stop_after_feasible shorter candidates are feasible
  kSkippedBudget,          ///< not optimized: the replan's evaluation budget is spent
  kPathTooShort,           ///< too few control points to optimize (never reached the optimizer)
  kOptimizerFailed,        ///< the optimizer returned no trajectory to CHECK
  kLimits,                 ///< CHECK: v or a above the limits (+ tolerance)
  kObstacle,               ///< CHECK: obstacle clearance below the required one
  kPeer,                   ///< CHECK: closer to a peer than r_i + r_k + margin
};
inline constexpr std::size_t kVerdictCount = 9;
static_assert(static_cast<std::size_t>(CandidateVerdict::kPeer) + 1 == kVerdictCount);
const char* toString(CandidateVerdict verdict);

/// What happened to one topological candidate.
struct CandidateOutcome {
  Path path;  ///< the front-end path
  /// Why it ended as it did; a default-constructed outcome counts as an optimizer failure.
  CandidateVerdict verdict = CandidateVerdict::kOptimizerFailed;
  double cost = 0.0;  ///< final J (eq. 5)
  std::string note;   ///< optimizer status / why it was rejected, with the numbers
  double optimize_ms = 0.0;
  int evaluations = 0;  ///< optimizer evaluations, summed over the slower retries
  /// A waiting candidate (source waiting): it comes to rest short of the local goal, before a peer
  /// conflict.
  bool waiting = false;
  traj::UniformBspline trajectory;
  /// Within v_max/a_max (+5%) and clearances after optimization.
  [[nodiscard]] bool feasible() const { return verdict == CandidateVerdict::kFeasible; }
  /// Dropped by Algorithm 1 (Pure).
  [[nodiscard]] bool prunedByPeers() const { return verdict == CandidateVerdict::kPrunedByPeers; }
  /// The optimizer ran on it (whatever came out).
  [[nodiscard]] bool optimized() const;
};

/// Wall-clock breakdown, filled only when the planner is given a clock (it has none of its own).
struct PlanTiming {
  double frontend_ms = 0.0;  ///< Topo-PRM (+ A* fallback)
  double prune_ms = 0.0;     ///< Algorithm 1 against peers
  double optimize_ms = 0.0;  ///< all candidate optimizations
  double check_ms = 0.0;     ///< CHECK of the chosen trajectory
  double total_ms = 0.0;
  /// Thread CPU time of the whole plan call, measured by the caller (Agent::runPlan) with its
  /// CPU clock whatever the compute model; 0 without one. Statistics only: nothing decides on it.
  double cpu_ms = 0.0;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kInvalidRequest;
  std::string reason;
  traj::UniformBspline trajectory;  ///< valid when status == kSuccess; ends at rest
  std::vector<CandidateOutcome> candidates;
  int chosen = -1;  ///< index into candidates
  bool used_astar = false;
  int topo_paths = 0;
  /// The chosen trajectory is a waiting plan (source waiting): it stops short of the local goal,
  /// before the earliest conflict of the best way there.
  bool waiting = false;
  PlanTiming timing;
  [[nodiscard]] bool ok() const { return status == PlanStatus::kSuccess; }
};

/// The status of a replan none of whose candidates was chosen, from the candidates' verdicts: a
/// peer CHECK failure wins over an obstacle CHECK failure, which wins over everything else
/// (kOptimizationFailed). kFeasible verdicts are ignored (a feasible candidate that was not
/// chosen, e.g. one with a NaN cost, does not make the replan a success).
PlanStatus failureStatus(std::span<const CandidateVerdict> verdicts);
/// The status of a replan whose front end produced these candidates: kSuccess when one is
/// feasible, failureStatus otherwise.
PlanStatus planStatus(std::span<const CandidateVerdict> verdicts);
/// The verdicts of the candidates, in order.
std::vector<CandidateVerdict> verdicts(const PlanResult& result);
/// Candidates per verdict class, indexed by static_cast<std::size_t>(verdict).
std::array<int, kVerdictCount> verdictCounts(const PlanResult& result);

/// Anything that plans one drone's next trajectory (the real Planner, or a test double).
class TrajectoryPlanner {
 public:
  virtual ~TrajectoryPlanner() = default;
  virtual PlanResult plan(const PlanRequest& request) = 0;
};

}  // namespace swarmplan::planner

namespace swarmplan {
template <>
struct EnumNames<planner::PlanStatus> {
  using S = planner::PlanStatus;
  static constexpr std::array table{NamedValue{S::kSuccess, "success"},
                                    NamedValue{S::kStartInCollision, "start in collision"},
                                    NamedValue{S::kGoalUnreachable, "goal unreachable"},
                                    NamedValue{S::kNoPath, "no path"},
                                    NamedValue{S::kOptimizationFailed, "optimization failed"},
                                    NamedValue{S::kCollidesWithObstacle, "collides with obstacle"},
                                    NamedValue{S::kCollidesWithPeer, "collides with peer"},
                                    NamedValue{S::kInvalidRequest, "invalid request"}};
};
template <>
struct EnumNames<planner::CandidateVerdict> {
  using V = planner::CandidateVerdict;
  static constexpr std::array table{
      NamedValue{V::kFeasible, "feasible"},
      NamedValue{V::kPrunedByPeers, "pruned by peers"},
      NamedValue{V::kSkippedEnoughFeasible, "skipped: enough feasible"},
      NamedValue{V::kSkippedBudget, "skipped: budget"},
      NamedValue{V::kPathTooShort, "path too short"},
      NamedValue{V::kOptimizerFailed, "optimizer failed"},
      NamedValue{V::kLimits, "CHECK limits"},
      NamedValue{V::kObstacle, "CHECK obstacle"},
      NamedValue{V::kPeer, "CHECK peer"}};
  static_assert(table.size() == planner::kVerdictCount);
};
}  // namespace swarmplan
