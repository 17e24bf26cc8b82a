// The stages of Planner::plan that the pipeline names (pipeline.h), as free functions of the
// maps and options: aim rules (aim_rules.cc) and candidate sources (source_*.cc). Each is proven
// on its own constructed scene (tests/planner_stages_test.cc).
#pragma once

#include <optional>
#include <vector>

#include "swarmplan/map/distance_field.h"
#include "swarmplan/map/occupancy_grid.h"
#include "swarmplan/planner/plan_types.h"
#include "swarmplan/planner/planner_options.h"

namespace swarmplan::planner {

/// What a stage reads: the planner's options and maps (the inflated grid of the front end, the
/// obstacle field of the optimizer).
struct StageContext {
  const PlannerOptions& options;
  const map::OccupancyGrid& inflated;
  const map::DistanceField& field;
};

// --- Aim rules (aim_rules.cc) ---

/// yield_rest_points: the nearest point to `aim` at least J_w's C (in J_w's ellipsoidal metric)
/// from every peer's rest point (the end of its stored trajectory), on horizontal rings
/// rest_step_m apart, free in the inflated grid and no closer to the start than
/// rest_min_ahead_m; `aim` itself when it is the final goal, when it is clear, or when no clear
/// point is found.
[[nodiscard]] Vec3 yieldRestPoints(const StageContext& ctx, const PlanRequest& request,
                                   const Vec3& aim);

/// pin_goal: the plan from `request` ends at rest exactly at its final goal (the local goal is
/// the final goal and the start within pin_goal_within_m of it).
[[nodiscard]] bool pinsGoal(const PlannerOptions& options, const PlanRequest& request);

// --- Candidate sources (source_*.cc) ---

/// committed_way: the rest of the committed trajectory from the start (PlanRequest::
/// committed_way), when it is a way (at least two voxels long), free in the inflated grid, and
/// ends at `local_goal` or sees it in the inflated grid (then extended straight to it).
[[nodiscard]] std::optional<Path> committedWay(const StageContext& ctx, const PlanRequest& request,
                                               const Vec3& local_goal);

/// The earliest time a trajectory comes within J_w's C of a peer, and that peer.
struct PeerConflict {
  double t_s;
  const traj::PeerTrajectory* peer;
};
[[nodiscard]] std::optional<PeerConflict> earliestPeerConflict(const StageContext& ctx,
                                                               const traj::UniformBspline& failed,
                                                               const PlanRequest& request);

/// peer_detours: paths start -> beside the conflict's peer -> local goal, C + detour_extra_m
/// off the peer's position at the conflict, on either side (the drone's own side first); only
/// those free and in sight in the inflated grid.
[[nodiscard]] std::vector<Path> peerDetours(const StageContext& ctx,
                                            const traj::UniformBspline& failed,
                                            const PeerConflict& conflict,
                                            const PlanRequest& request);

/// waiting: the way of `failed` from the start to the furthest point before `conflict_t_s`
/// (its earliest conflict: with a peer, earliestPeerConflict, or with space the drone has not
/// observed, Planner::firstUnobservedTime) that keeps C from every peer from then on (nullopt
/// without such a point at least waiting_min_ahead_m ahead and waiting_min_gain_m nearer the
/// goal than committed_rest); the path ends at the stop point.
[[nodiscard]] std::optional<Path> waitingPath(const StageContext& ctx,
                                              const traj::UniformBspline& failed,
                                              double conflict_t_s, const PlanRequest& request);

}  // namespace swarmplan::planner
