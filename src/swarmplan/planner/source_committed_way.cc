// Candidate source committed_way (planner_stages.h).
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

std::optional<Path> committedWay(const StageContext& ctx, const PlanRequest& req,
                                 const Vec3& local_goal) {
  if (req.committed_way.size() < 2) return std::nullopt;
  const double res = ctx.inflated.resolution();
  Path way = req.committed_way;
  way.front() = req.start.pos_m;
  if (pathLength(way) < 2.0 * res) return std::nullopt;  // a stop, not a way
  // Held to the front end's standard: free in the inflated grid, as a Topo-PRM path is (a way
  // planned on an older map may now hug an obstacle seen since, where the optimizer's and the
  // CHECK's clearance on a voxel map is optimistic).
  for (std::size_t i = 1; i < way.size(); ++i) {
    if (!map::lineOfSight(ctx.inflated, way[i - 1], way[i])) return std::nullopt;
  }
  // The way must end at the local goal the other candidates end at: a straight segment from its
  // end, in sight in the inflated grid, or none.
  if ((way.back() - local_goal).norm() > 1e-9) {
    if (!map::lineOfSight(ctx.inflated, way.back(), local_goal)) return std::nullopt;
    way.push_back(local_goal);
  }
  return way;
}

}  // namespace swarmplan::planner
