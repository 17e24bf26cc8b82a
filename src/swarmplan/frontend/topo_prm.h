// Topological PRM with UVD equivalence (after Zhou et al., ICRA 2020): finds several
// topologically distinct collision-free paths from start to goal.
//
// Steps: (1) draw samples uniformly in a box aligned with start->goal (a sample outside the map
// bounds, in an occupied voxel or with clearance < min_clearance_m is rejected, so the box is
// effectively clipped to the map); a sample that sees no guard becomes a guard, one that sees
// exactly two guards becomes a connector between them unless an existing connector of the same
// two guards gives a UVD-equivalent path (then the shorter of the two is kept). Start and goal
// are guards. (2) Prune dead ends (guards with <= 1 connector, repeatedly). (3) Enumerate simple
// start->goal paths by a capped DFS (neighbours nearest the goal first). (4) Keep the
// max_short_paths with fewest nodes, plus the straight line when start sees goal; shortcut
// each; drop UVD-equivalent ones (the shorter survives); return up to max_paths, shortest first,
// no longer than max_length_ratio times the shortest. Each step is a stage of topo_stages.h that
// takes and returns values: sampleRoadmap (1), pruneDeadEnds (2), enumeratePaths (3),
// keepFewestNodes, shortenAndFilter and selectK (4).
//
// The search is clock-free and deterministic for a given Rng state: its work is bounded by
// max_samples / max_idle_samples (sampling), max_dfs_expansions / max_raw_paths (enumeration)
// and the caps of the post-processing, never by wall time; memory by max_samples. Timing is the
// caller's business.
//
// Outcomes (TopoStatus):
//  - kSuccess: 1..max_paths paths, shortest first, each starting exactly at start and ending
//    exactly at goal, every segment lineOfSight on the inflated grid.
//  - kStartEqualsGoal: |goal - start| <= same_point_tolerance_m; paths holds the one trivial
//    path {start, goal} (so a caller that hovers can use it), graph and stats are empty.
//  - kStartOutsideMap / kGoalOutsideMap, kStartInCollision / kGoalInCollision (in an occupied
//    voxel of the inflated grid), kNoPath: paths is empty and reason says why.
// No exception escapes search() for any start/goal; SP_CHECK fires only for invalid options.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "swarmplan/common/rng.h"
#include "swarmplan/common/types.h"
#include "swarmplan/frontend/uvd.h"
#include "swarmplan/map/distance_field.h"
#include "swarmplan/map/occupancy_grid.h"

namespace swarmplan::frontend {

struct TopoPrmOptions {
  // Sampling box, aligned with start->goal: half extents 0.5*|goal-start| + inflation.
  double inflation_along_m = 1.0;     ///< along start->goal
  double inflation_lateral_m = 3.5;   ///< horizontal, perpendicular to start->goal
  double inflation_vertical_m = 1.0;  ///< third axis (vertical unless goal is above start)
  /// Samples closer than this to an obstacle (distance field) are dropped, metres.
  double min_clearance_m = 0.3;
  /// Random draws in the box, counting rejected ones (the hard bound on sampling work).
  int max_samples = 2000;
  /// Visibility-PRM stopping rule (Simeon, Laumond & Nissoux 2000): stop once this many
  /// consecutive draws added no guard; the guards then see about 1 - 1/M of the free box.
  /// Deterministic (a count, not a clock). <= 0: always draw max_samples.
  int max_idle_samples = 200;
  /// A guard farther than R from a sample counts as not visible from it, which bounds the
  /// visibility checks per sample (more guards appear in open space instead). R = max(
  /// max_guard_distance_m, max_guard_distance_per_length * |goal - start|), so long queries keep
  /// a roadmap that max_samples can fill. max_guard_distance_m <= 0: no limit.
  double max_guard_distance_m = 5.0;
  double max_guard_distance_per_length = 0.25;
  /// Start->goal path enumeration: stop after this many paths...
  int max_raw_paths = 300;
  /// ...or after this many DFS node expansions (guards against exponential blow-up).
  int max_dfs_expansions = 20000;
  /// Raw paths with the fewest nodes that get shortcut and compared.
  int max_short_paths = 25;
  /// K: at most this many paths are returned.
  int max_paths = 5;
  /// Paths longer than this ratio times the shortest are dropped.
  double max_length_ratio = 5.5;
  /// Spacing of the candidate points of the shortcutting, in voxels of the grid.
  double shortcut_step_voxels = 2.0;
  /// Shortcut points closer than this to an obstacle are pushed along the distance gradient, m.
  double push_clearance_m = 0.3;
  /// UVD test of the final pruning: one point pair per voxel of the longer path, capped.
  UvdOptions uvd;
  /// UVD test deciding whether a new connector is redundant. It runs for most samples, so it is
  /// coarser (one pair per two voxels): only an obstacle narrower than ~2 voxels plus the
  /// inflation could slip between two pair segments and merge two classes.
  UvdOptions connector_uvd{0.5, 100};
  /// |goal - start| at or below this is kStartEqualsGoal, metres.
  double same_point_tolerance_m = 1e-3;
};

enum class TopoStatus {
  kSuccess,
  kStartEqualsGoal,
  kStartOutsideMap,
  kGoalOutsideMap,
  kStartInCollision,
  kGoalInCollision,
  kNoPath,
};
const char* toString(TopoStatus status);

enum class TopoNodeKind : std::uint8_t { kStart, kGoal, kGuard, kConnector };

/// The roadmap after dead-end pruning (for drawing and debugging).
struct TopoGraph {
  std::vector<Vec3> positions;
  std::vector<TopoNodeKind> kinds;
  std::vector<std::pair<int, int>> edges;  ///< indices into positions
};

struct TopoStats {
  int samples_drawn = 0;     ///< random draws (<= max_samples)
  bool converged = false;    ///< sampling stopped early by max_idle_samples
  int samples_rejected = 0;  ///< outside bounds, occupied, or below min_clearance
  int guards = 0;            ///< including start and goal
  int connectors = 0;
  int connectors_replaced = 0;  ///< UVD-redundant connectors moved to a shorter sample
  int nodes_after_pruning = 0;
  int dfs_expansions = 0;
  bool dfs_truncated = false;   ///< a DFS cap was hit
  int raw_paths = 0;            ///< start->goal paths found by the DFS (+1 for the straight line)
  int short_paths = 0;          ///< candidates kept for shortcutting
  int paths_after_pruning = 0;  ///< after dropping UVD-equivalent candidates
  int paths_returned = 0;
};

struct TopoResult {
  TopoStatus status = TopoStatus::kNoPath;
  std::string reason;
  std::vector<Path> paths;  ///< shortest first
  TopoStats stats;
  TopoGraph graph;
  [[nodiscard]] bool ok() const { return status == TopoStatus::kSuccess; }
};

class TopoPrm {
 public:
  /// SP_CHECKs the options (positive counts and distances).
  explicit TopoPrm(TopoPrmOptions options = {});

  [[nodiscard]] const TopoPrmOptions& options() const { return options_; }

  /// inflated_grid: occupancy inflated by the drone radius (visibility = map::lineOfSight on it).
  /// field: distance to obstacles (normally the Esdf of the non-inflated map), for clearance and
  /// push-off. Draws only from rng.
  TopoResult search(const Vec3& start, const Vec3& goal, const map::OccupancyGrid& inflated_grid,
                    const map::DistanceField& field, Rng& rng) const;
  /// Same with a fresh Rng(seed).
  TopoResult search(const Vec3& start, const Vec3& goal, const map::OccupancyGrid& inflated_grid,
                    const map::DistanceField& field, std::uint64_t seed) const;

 private:
  TopoPrmOptions options_;
};

}  // namespace swarmplan::frontend
