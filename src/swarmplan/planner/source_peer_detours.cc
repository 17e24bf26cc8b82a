// Candidate source peer_detours and the conflict it starts from (planner_stages.h).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "swarmplan/frontend/path_utils.h"
#include "swarmplan/map/raycast.h"
#include "swarmplan/planner/planner_stages.h"
#include "swarmplan/traj/trajectory_distance.h"

namespace swarmplan::planner {

std::optional<PeerConflict> earliestPeerConflict(const StageContext& ctx,
                                                 const traj::UniformBspline& failed,
                                                 const PlanRequest& req) {
  const auto& cost = ctx.options.optimizer.cost;
  std::optional<PeerConflict> out;
  for (const auto& peer : req.peers) {
    const auto t =
        traj::firstConflictTime(failed, peer.traj, req.start_time_s,
                                cost.swarmClearance(peer.radius_m), ctx.options.check_step_s);
    if (t && (!out || *t < out->t_s)) out = PeerConflict{*t, &peer};
  }
  return out;
}

std::vector<Path> peerDetours(const StageContext& ctx, const traj::UniformBspline& failed,
                              const PeerConflict& conflict, const PlanRequest& req) {
  const auto& cost = ctx.options.optimizer.cost;
  const double t_hit = conflict.t_s;
  const traj::PeerTrajectory* hit = conflict.peer;
  const Vec3& start = req.start.pos_m;
  const Vec3 q = failed.position(t_hit);
  const Vec3 p = hit->traj.position(t_hit);
  Vec3 along = req.local_goal - start;
  along.z() = 0.0;
  if (along.norm() < 1e-6) return {};
  along.normalize();
  // Sideways, horizontal: the side the drone is on first (the right-hand side when head on).
  Vec3 side = q - p;
  side.z() = 0.0;
  side -= side.dot(along) * along;
  if (side.norm() < 1e-3) side = Vec3(along.y(), -along.x(), 0.0);
  side.normalize();
  const double d = cost.swarmClearance(hit->radius_m) + ctx.options.detour_extra_m;
  std::vector<Path> out;
  for (const double sign : {1.0, -1.0}) {
    const Vec3 w = p + sign * d * side;
    if (!ctx.inflated.bounds().contains(w) || ctx.inflated.occupiedAt(w)) continue;
    if (!map::lineOfSight(ctx.inflated, start, w) ||
        !map::lineOfSight(ctx.inflated, w, req.local_goal))
      continue;
    out.push_back(Path{start, w, req.local_goal});
  }
  return out;
}

}  // namespace swarmplan::planner
