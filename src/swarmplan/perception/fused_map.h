// Per-drone map fused from its own depth frames: log-odds occupancy, a binary view of it, the
// ESDF of that binary view (updated locally) and an inflated copy for the front end.
//
// Per frame every voxel gets at most one update: a hit if any ray ended in it, else a miss if any
// ray passed through it (hits win, as in OctoMap). A ray (map::traverse) marks the voxels from the
// camera up to its hit as missed and the voxel the ray enters at the hit point as hit; a ray
// without a hit (or whose noisy range exceeds max range) marks misses up to max range; a dropout
// (NaN: the surface gave no return) is skipped, it says nothing about its ray. Rays are
// clipped to the bounds; a hit outside the grid (the floor plane at bounds.min.z) is not stored.
// Two safety-first departures from plain log-odds (both options): a hit on a voxel believed free
// restarts it from 0, and a voxel believed occupied is cleared only by rays passing close to its
// centre (by default never: a hit voxel keeps its hits, hitBoxes()). Together they keep every observed voxel whose centre lies deeper than
// occupied_clear_radius_m inside an obstacle occupied (the ground truth marks voxels by their
// centres; a grazing ray through the free sliver of such a voxel is no evidence against it).
// The price: an occupied voxel (e.g. a noise phantom) is cleared only once some ray passes that
// close to its centre, which a moving camera soon provides but a static one may never.
//
// Voxel states: unknown (never updated), occupied (log-odds >= occupied threshold) or free.
// The binary view marks occupied voxels plus, with UnknownPolicy::kOccupied, unknown ones, and,
// with occluded_layer, the unknown voxels right behind a seen surface (below).
//
// Occluded layer (a prior, not an observation): obstacles have thickness and height, and the
// voxel right behind a surface voxel a ray hit is hidden from that camera, as are the parts of
// the surface above and below the camera's vertical field of view. Without the prior a thin wall seen
// from one side is one voxel thick in the map however thick it is (the far layer stays unknown =
// free), and a drone passing the wall's end plans around a corner that is not where the map says.
// With it, for every hit the never-observed voxel across the hit voxel's far face (opposite the
// face the ray entered through, which follows the surface rather than the ray, so a ray grazing a
// wall's end does not put the prior past the end) counts as occupied in the binary view (and so
// in the ESDF and the inflated grid) until a ray observes it: any miss through it frees it (it
// has no log-odds to outvote), any hit keeps it occupied. It stays unknown in state() and in the
// statistics. The same holds for the column of a hit voxel: the never-observed voxels above and
// below it, up to the first observed one, count as occupied until observed. Without it the top
// of a wall the camera saw only up to its vertical field of view is free in the map, and the
// front end and the optimizer plan over it, into space the drone can never observe before it
// gets there (and the known window then refuses every such plan).
//
// ESDF exactness (see map::Esdf::updateBox): after a frame the field is recomputed only on the
// box of voxels whose binary state changed, grown by the margin. Inside that box a value is exact
// when its true magnitude is at most the margin; larger values may be overestimated, never
// underestimated. The inflated grid is recomputed on the changed box grown by the inflation
// radius and is exact everywhere (the margin is raised to at least twice the inflation).
//
// Clock-free: the caller measures time.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarmplan/common/enum_names.h"
#include "swarmplan/common/params.h"
#include "swarmplan/common/types.h"
#include "swarmplan/map/box_clearance.h"
#include "swarmplan/map/esdf.h"
#include "swarmplan/map/obstacles.h"
#include "swarmplan/map/occupancy_grid.h"
#include "swarmplan/perception/depth_camera.h"

namespace swarmplan::perception {

/// How voxels never observed appear in the binary view, the ESDF and the inflated grid.
enum class UnknownPolicy {
  kFree,      ///< optimistic (EGO-Swarm default)
  kOccupied,  ///< cautious: only observed-free space is free
};

enum class VoxelState { kUnknown, kFree, kOccupied };

struct FusedMapOptions {
  double hit_log_odds = 0.85;   ///< added to a voxel a ray ended in (p = 0.70)
  double miss_log_odds = -0.4;  ///< added to a voxel a ray passed through (p = 0.40)
  double min_log_odds = -2.0;   ///< clamp (p = 0.12)
  double max_log_odds = 3.5;    ///< clamp (p = 0.97)
  /// Occupied when log-odds >= this (p = 0.69). Below hit_log_odds, so one hit on an unknown
  /// voxel makes it occupied and one (close, see below) miss on a once-hit voxel frees it.
  double occupied_threshold_log_odds = 0.8;
  /// A hit on a voxel with negative log-odds restarts it from 0, so a newly seen surface is
  /// occupied at once instead of after outvoting earlier misses (grazing rays, moved obstacles).
  bool hit_overrides_free = true;
  /// A ray clears a voxel believed occupied only when it passes within this distance of the
  /// voxel centre, so grazing rays through the free part of a surface voxel do not erode it.
  /// 0 (default): never; a noise-free ray cannot pass a hit point of a static world, so the hits
  /// stay (design.md, S-perception). A noisy camera wants > 0, or its phantoms stay for good.
  /// Values >= resolution * sqrt(3) / 2 disable the rule.
  double occupied_clear_radius_m = 0.0;
  UnknownPolicy unknown_policy = UnknownPolicy::kFree;
  /// The never-observed voxel behind each hit voxel, and those above and below it in its
  /// column, count as occupied until observed (see the header comment).
  bool occluded_layer = true;
  /// Integrate every stride-th pixel along both image axes. 2 (a quarter of the rays) keeps the
  /// ray spacing at 5 m (0.125 m with 160 px over 90 deg) below a 0.2 m voxel and costs a
  /// quarter of the traversal time; 1 uses every pixel.
  int pixel_stride = 2;
  double esdf_margin_m = 1.0;  ///< growth of the changed box for the local ESDF update
  double inflation_m = 0.2;    ///< drone radius: inflated = occupied voxel centre within this
};

/// The perception.fusion section of a scenario: every member but inflation_m, which a scenario
/// does not set (setup/ gives it the ground-truth map's inflation, radius + tracking bound +
/// planner.safety_margin_m).
const ParamTable<FusedMapOptions>& fusedMapParams();

/// The rules across the rows of fusedMapParams() that FusedMap requires: "key: what is wrong
/// (allowed: ...)" for the first one `o` breaks, "" when it keeps them all.
[[nodiscard]] std::string fusedMapOptionsError(const FusedMapOptions& o);

/// Counters since construction.
struct FusedMapStats {
  std::uint64_t frames = 0;
  std::uint64_t rays = 0;            ///< rays integrated
  std::uint64_t voxel_visits = 0;    ///< voxels visited by the traversals (with repeats)
  std::uint64_t voxel_updates = 0;   ///< log-odds updates (at most one per voxel and frame)
  std::uint64_t voxels_changed = 0;  ///< binary state flips
  std::uint64_t occluded_voxels = 0; ///< never-observed voxels set occupied by the occluded layer
  std::uint64_t esdf_updates = 0;    ///< local ESDF recomputations
  std::uint64_t esdf_voxels = 0;     ///< voxels recomputed by them (grown boxes)
};

/// Inclusive voxel box.
struct VoxelBox {
  Vec3i lo = Vec3i::Zero();
  Vec3i hi = Vec3i::Zero();
};

class FusedMap {
 public:
  /// Empty map (every voxel unknown) over the same bounds and resolution as the ground truth.
  /// Throws UsageError on inconsistent options.
  FusedMap(const map::Bounds& bounds, double resolution_m, const FusedMapOptions& options = {});

  /// fuseFrame() followed by updateDistanceField().
  void integrate(const DepthImage& image);
  /// Updates log-odds and the binary view from one frame; the ESDF and the inflated grid are
  /// stale until updateDistanceField().
  void fuseFrame(const DepthImage& image);
  /// Observes every voxel whose centre lies within `radius_m` of `center` as free (one miss
  /// update each, as from a ray through it), e.g. the space around a drone at take-off. The ESDF
  /// and the inflated grid are stale until updateDistanceField().
  void markFree(const Vec3& center, double radius_m);
  /// Brings the ESDF and the inflated grid up to date with every frame fused since the last call
  /// (one local update over the union of the changed boxes). No-op when nothing changed.
  void updateDistanceField();

  /// Binary occupancy (unknown per policy; outside the bounds occupied).
  [[nodiscard]] const map::OccupancyGrid& occupancy() const { return esdf_.grid(); }
  /// Signed distance field of occupancy(), for the optimizer.
  [[nodiscard]] const map::Esdf& esdf() const { return esdf_; }
  /// occupancy() inflated by inflation_m, for the front end.
  [[nodiscard]] const map::OccupancyGrid& inflated() const { return inflated_; }

  [[nodiscard]] VoxelState state(const Vec3i& idx) const;
  /// State at a point; outside the bounds: kOccupied.
  [[nodiscard]] VoxelState stateAt(const Vec3& p) const;
  [[nodiscard]] bool known(const Vec3i& idx) const { return state(idx) != VoxelState::kUnknown; }
  /// Per voxel (OccupancyGrid::linear order) the box of the hit points that fell in it while it
  /// is occupied (map::SubBox, in 1/255 of a voxel, rounded outwards); empty for a voxel with no
  /// hit since it last became occupied (occluded layer) and for every free one.
  [[nodiscard]] const std::vector<map::SubBox>& hitBoxes() const { return hit_boxes_; }
  /// One byte per voxel (OccupancyGrid::linear order); a voxel some ray or markFree() has
  /// updated has kObservedFlag set (the occluded layer's voxels do not).
  [[nodiscard]] const std::vector<std::uint8_t>& observationFlags() const { return flags_; }
  static constexpr std::uint8_t kObservedFlag = 1;
  /// Log-odds of a voxel inside the grid (0 when unknown).
  [[nodiscard]] double logOdds(const Vec3i& idx) const;

  /// Changed box (before growth) of the last local ESDF update, if there was one.
  [[nodiscard]] const std::optional<VoxelBox>& lastUpdateBox() const { return last_box_; }
  /// Margin actually used by updateBox: max(ceil(esdf_margin_m / res), 2 * inflation voxels).
  [[nodiscard]] int esdfMarginVoxels() const { return margin_voxels_; }
  [[nodiscard]] const FusedMapStats& stats() const { return stats_; }
  [[nodiscard]] const FusedMapOptions& options() const { return options_; }

 private:
  void markVoxel(std::size_t linear, std::uint8_t bit);
  /// The occluded layer's column: the never-observed voxels above and below a hit voxel.
  void occludeColumn(const Vec3i& hit);
  /// Applies the per-frame hit/miss bits of the touched voxels to the log-odds and binary view.
  void applyMarks();
  void refreshInflated(const Vec3i& lo, const Vec3i& hi);

  FusedMapOptions options_;
  map::Esdf esdf_;
  map::OccupancyGrid inflated_;
  std::vector<float> log_odds_;          // one per voxel, OccupancyGrid::linear order
  std::vector<std::uint8_t> flags_;      // kObserved | per-frame kHit / kMiss bits
  std::vector<map::SubBox> hit_boxes_;   // see hitBoxes()
  std::vector<std::uint32_t> touched_;   // voxels with a per-frame bit set
  std::optional<VoxelBox> pending_box_;  // changed since the last updateDistanceField()
  std::optional<VoxelBox> last_box_;
  int margin_voxels_ = 0;
  int inflation_voxels_ = 0;
  FusedMapStats stats_;
};

}  // namespace swarmplan::perception

namespace swarmplan {
template <>
struct EnumNames<perception::UnknownPolicy> {
  static constexpr std::array table{NamedValue{perception::UnknownPolicy::kFree, "free"},
                                    NamedValue{perception::UnknownPolicy::kOccupied, "occupied"}};
};
}  // namespace swarmplan
