// The guide: a global route from the drone to its final goal on the static inflated grid (grid
// A*), and the local goal each replan aims at along it (docs/design.md, "Liveness").
//
// The straight line to a far goal leads into walls in a maze or beside a wall with one gap: the
// local goal then sits behind the wall and the local front end finds no way there. Along the
// guide, the local goal is the furthest point at most horizon_m of route ahead that the start
// sees in the inflated grid (a carrot), so every replan's goal lies on a route that exists. The
// route is planned once and again only when the drone has left it by more than rebuild_m (it
// gave way) or when a route segment ahead that was clear is now blocked (the drone's own map
// grew), so it costs one A* per drone and map change, not one per replan.
#pragma once

#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "swarmplan/common/types.h"
#include "swarmplan/frontend/astar.h"
#include "swarmplan/map/occupancy_grid.h"

namespace swarmplan::planner {

struct GuideOptions {
  double rebuild_m = 2.0;          ///< re-plan the route when the start is this far from it
  double sample_step_m = 0.2;      ///< carrot candidates along the route, this far apart
  int max_expansions = 2'000'000;  ///< A* budget of one route
};

class GuidePath {
 public:
  explicit GuidePath(GuideOptions options = {});

  /// The local goal from `start` toward `goal`: the furthest visible point of the route within
  /// horizon_m of route ahead. nullopt without a route (A* failed): the caller aims straight.
  std::optional<Vec3> localGoal(const Vec3& start, const Vec3& goal, double horizon_m,
                                const map::OccupancyGrid& inflated);

  /// The current route (empty before the first call or when A* failed).
  [[nodiscard]] const Path& route() const { return route_; }
  /// The goal of the current route (NaN before the first call).
  [[nodiscard]] const Vec3& goal() const { return goal_; }
  /// Routes planned so far (A* calls).
  [[nodiscard]] int builds() const { return builds_; }

 private:
  /// Nearest point of the route to p: segment index and distance.
  [[nodiscard]] std::pair<int, double> nearest(const Vec3& p, Vec3* closest) const;
  void build(const Vec3& start, const Vec3& goal, const map::OccupancyGrid& inflated);
  /// True when a segment within horizon_m ahead of segment seg was clear at build time and is
  /// blocked in `inflated` now.
  [[nodiscard]] bool blockedAhead(int seg, double horizon_m,
                                  const map::OccupancyGrid& inflated) const;
  /// The furthest route point (from `closest` on segment seg on) within horizon_m of route that
  /// `start` sees; nullopt when it sees none.
  [[nodiscard]] std::optional<Vec3> visibleCarrot(const Vec3& start, const Vec3& closest, int seg,
                                                  double horizon_m,
                                                  const map::OccupancyGrid& inflated) const;

  GuideOptions options_;
  frontend::AStar astar_;
  Path route_;
  std::vector<bool> clear_;  ///< per segment: in sight end to end when the route was planned
  Vec3 goal_ = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  int builds_ = 0;
};

}  // namespace swarmplan::planner
