#include "swarmplan/planner/guide_path.h"

#include <algorithm>
#include <limits>

#include "swarmplan/map/raycast.h"

namespace swarmplan::planner {
namespace {

frontend::AStarOptions routeOptions(const GuideOptions& o) {
  frontend::AStarOptions a;
  a.max_expansions = o.max_expansions;
  a.snap_radius_voxels = 4;
  a.simplify = true;
  return a;
}

}  // namespace

GuidePath::GuidePath(GuideOptions options) : options_(options), astar_(routeOptions(options)) {}

std::pair<int, double> GuidePath::nearest(const Vec3& p, Vec3* closest) const {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < route_.size(); ++i) {
    const Vec3 a = route_[i], ab = route_[i + 1] - a;
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Vec3 c = a + u * ab;
    const double d = (p - c).norm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
      *closest = c;
    }
  }
  return {best, best_d};
}

void GuidePath::build(const Vec3& start, const Vec3& goal, const map::OccupancyGrid& inflated) {
  ++builds_;
  goal_ = goal;
  const frontend::AStarResult r = astar_.search(start, goal, inflated);
  route_ = r.ok() ? r.path : Path{};
  if (route_.size() == 1) route_.push_back(route_.front());
  clear_.assign(route_.size() > 0 ? route_.size() - 1 : 0, false);
  for (std::size_t i = 0; i + 1 < route_.size(); ++i) {
    clear_[i] = map::lineOfSight(inflated, route_[i], route_[i + 1]);
  }
}

bool GuidePath::blockedAhead(int seg, double horizon_m, const map::OccupancyGrid& inflated) const {
  double walked = 0.0;
  for (auto i = static_cast<std::size_t>(seg); i + 1 < route_.size() && walked <= horizon_m; ++i) {
    if (clear_[i] && !map::lineOfSight(inflated, route_[i], route_[i + 1])) return true;
    walked += (route_[i + 1] - route_[i]).norm();
  }
  return false;
}

std::optional<Vec3> GuidePath::localGoal(const Vec3& start, const Vec3& goal, double horizon_m,
                                         const map::OccupancyGrid& inflated) {
  Vec3 closest = start;
  const bool have = route_.size() >= 2 && (goal - goal_).norm() <= 1e-9;
  auto [seg, off] = have ? nearest(start, &closest) : std::pair{0, 0.0};
  // A new goal, a drone off the route, or a map that changed under the route: plan it (again).
  if (!have || off > options_.rebuild_m || blockedAhead(seg, horizon_m, inflated)) {
    build(start, goal, inflated);
    if (route_.size() < 2) return std::nullopt;
    seg = nearest(start, &closest).first;
  }
  const std::optional<Vec3> seen = visibleCarrot(start, closest, seg, horizon_m, inflated);
  if (seen && (*seen - start).norm() >= 0.5) return seen;
  // A start inside the inflation margin sees nothing: then the route point kMinAhead ahead.
  constexpr double kMinAhead = 1.5;
  double left = kMinAhead;
  Vec3 a = closest;
  for (auto i = static_cast<std::size_t>(seg) + 1; i < route_.size(); ++i) {
    const double len = (route_[i] - a).norm();
    if (len >= left) return Vec3(a + (route_[i] - a) * (left / len));
    left -= len;
    a = route_[i];
  }
  return route_.back();
}

std::optional<Vec3> GuidePath::visibleCarrot(const Vec3& start, const Vec3& closest, int seg,
                                             double horizon_m,
                                             const map::OccupancyGrid& inflated) const {
  // Walk the route ahead of the nearest point; keep the furthest sample the start sees.
  std::optional<Vec3> carrot;
  double walked = 0.0;
  Vec3 from = closest;
  for (std::size_t i = static_cast<std::size_t>(seg) + 1; i < route_.size(); ++i) {
    const Vec3 to = route_[i];
    const double len = (to - from).norm();
    for (double s = std::min(options_.sample_step_m, len); len > 0.0;
         s = std::min(s + options_.sample_step_m, len)) {
      if (walked + s > horizon_m) return carrot;
      const Vec3 p = from + (to - from) * (s / len);
      if (!map::lineOfSight(inflated, start, p)) return carrot;
      carrot = p;
      if (s >= len) break;
    }
    walked += len;
    from = to;
  }
  return carrot;
}

}  // namespace swarmplan::planner
