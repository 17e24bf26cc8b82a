// Grid A* on the inflated occupancy grid: the fallback front end when Topo-PRM finds nothing.
//
// 26-connected moves between voxel centres, Euclidean step costs and the (consistent) 3-D octile
// heuristic. Diagonal moves may not cut corners: every voxel of the 2x2(x2) block a move spans
// must be free, so each returned segment is collision-free whatever the tie rule of the
// line-of-sight traversal. Work is bounded by max_expansions; memory by max_dense_voxels (dense
// node table) or, on bigger grids, by the expansions (hash map).
//
// Start/goal in an occupied voxel: snapped to the nearest free voxel centre within
// snap_radius_voxels (Euclidean voxel distance, ties broken by index), reported through
// start_snapped / goal_snapped; the path then begins (ends) at that voxel centre instead of the
// requested point. Without a free voxel in reach: kStartInCollision / kGoalInCollision.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "swarmplan/common/types.h"
#include "swarmplan/map/occupancy_grid.h"

namespace swarmplan::frontend {

struct AStarOptions {
  /// Node expansions before giving up with kExpansionLimit.
  int max_expansions = 200000;
  /// Search radius for snapping an occupied start/goal to a free voxel, voxels (0: no snapping).
  int snap_radius_voxels = 2;
  /// Weight on the heuristic (1: optimal on the grid; > 1: greedier, faster, suboptimal).
  double heuristic_weight = 1.0;
  /// Grids with at most this many voxels index nodes with a dense table (4 bytes per voxel,
  /// allocated per search); larger grids use a hash map bounded by the expansions.
  std::size_t max_dense_voxels = 4'000'000;
  /// Shortcut the voxel path by visibility (otherwise every voxel centre is returned).
  bool simplify = true;
};

enum class AStarStatus {
  kSuccess,
  kStartOutsideMap,
  kGoalOutsideMap,
  kStartInCollision,
  kGoalInCollision,
  kNoPath,
  kExpansionLimit,
};
const char* toString(AStarStatus status);

struct AStarResult {
  AStarStatus status = AStarStatus::kNoPath;
  std::string reason;
  /// Metres: start (or snapped start), voxel centres, goal (or snapped goal); simplified when
  /// options.simplify. Empty unless kSuccess.
  Path path;
  int expansions = 0;
  bool start_snapped = false;
  bool goal_snapped = false;
  double grid_cost_m = 0.0;  ///< A* cost of the voxel path (centre to centre)
  [[nodiscard]] bool ok() const { return status == AStarStatus::kSuccess; }
};

class AStar {
 public:
  /// SP_CHECKs the options.
  explicit AStar(AStarOptions options = {});
  [[nodiscard]] const AStarOptions& options() const { return options_; }

  /// Never throws for any start/goal (expected failures are statuses). A search that failed
  /// (no path, or the expansion limit) from the same start and goal voxels on the same grid
  /// contents (OccupancyGrid::revision) is answered from a small cache of failures with the
  /// same result, without searching again: a drone stuck where no path exists replans every
  /// period from about the same voxel (issue 31: 276 ms per failed replan). Not thread-safe:
  /// one AStar per planner.
  AStarResult search(const Vec3& start, const Vec3& goal,
                     const map::OccupancyGrid& inflated_grid) const;
  /// Searches answered from the failure cache.
  [[nodiscard]] std::int64_t cachedFailures() const { return cached_failures_; }

 private:
  struct Failure {
    std::uint64_t revision = 0;
    Vec3i start = Vec3i::Zero(), goal = Vec3i::Zero();
    AStarResult result;  ///< as the search returned it
  };
  static constexpr std::size_t kFailuresKept = 8;

  AStarOptions options_;
  mutable std::vector<Failure> failures_;  // the latest kFailuresKept, oldest first
  mutable std::int64_t cached_failures_ = 0;
};

}  // namespace swarmplan::frontend
