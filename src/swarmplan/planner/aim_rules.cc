// Aim rules of the pipeline (planner_stages.h): yield_rest_points, pin_goal.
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

Vec3 yieldRestPoints(const StageContext& ctx, const PlanRequest& req, const Vec3& aim) {
  if (req.peers.empty()) return aim;
  if (req.goal && (aim - *req.goal).norm() <= 1e-6) return aim;  // G1: never away from the goal
  const auto& cost = ctx.options.optimizer.cost;
  // Clear of every peer's rest point by C in J_w's metric (eq. 7: E = diag(1, 1, 1/c)); the rest
  // points are evaluated once, not for every probed point.
  const double sqrt_c = std::sqrt(cost.ellipsoid_c);
  std::vector<std::pair<Vec3, double>> rests;  // (rest point, C^2)
  rests.reserve(req.peers.size());
  for (const auto& peer : req.peers) {
    const double c = cost.swarmClearance(peer.radius_m);
    rests.emplace_back(peer.traj.position(peer.traj.endTime()), c * c);
  }
  const auto clear = [&](const Vec3& p) {
    for (const auto& [rest, c2] : rests) {
      Vec3 d = rest - p;
      d.z() /= sqrt_c;
      if (d.squaredNorm() < c2) return false;
    }
    return true;
  };
  if (clear(aim)) return aim;
  // The nearest clear point to the aim: on horizontal rings around it, free in the inflated
  // grid, no closer to the start than rest_min_ahead_m.
  const double c_max = cost.swarmClearance(ctx.options.radius_m);
  constexpr int kDirections = 16;
  for (double r = ctx.options.rest_step_m; r <= 2.0 * c_max + 1e-9; r += ctx.options.rest_step_m) {
    std::optional<Vec3> best;
    double best_goal = std::numeric_limits<double>::infinity();
    for (int k = 0; k < kDirections; ++k) {
      const double th = 2.0 * M_PI * k / kDirections;
      const Vec3 p = aim + r * Vec3(std::cos(th), std::sin(th), 0.0);
      if ((p - req.start.pos_m).norm() < ctx.options.rest_min_ahead_m) continue;
      if (!ctx.inflated.bounds().contains(p) || ctx.inflated.occupiedAt(p) || !clear(p)) continue;
      const double to_goal = req.goal ? (p - *req.goal).norm() : 0.0;  // ties: nearer the goal
      if (to_goal < best_goal) {
        best_goal = to_goal;
        best = p;
      }
    }
    if (best) return *best;
  }
  return aim;
}

bool pinsGoal(const PlannerOptions& options, const PlanRequest& req) {
  return options.pipeline.has(AimRule::kPinGoal) && req.goal &&
         (req.local_goal - *req.goal).norm() < 1e-6 &&
         (req.start.pos_m - *req.goal).norm() <= options.pin_goal_within_m;
}

}  // namespace swarmplan::planner
