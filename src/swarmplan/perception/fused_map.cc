#include "swarmplan/perception/fused_map.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "swarmplan/common/check.h"
#include "swarmplan/map/raycast.h"

namespace swarmplan::perception {
namespace {

constexpr std::uint8_t kObserved = FusedMap::kObservedFlag;
constexpr std::uint8_t kHit = 2;   // hit in the frame being fused
constexpr std::uint8_t kMiss = 4;  // passed through in the frame being fused
constexpr std::uint8_t kOccluded = 8;  // never observed, behind a hit of the frame being fused
constexpr std::uint8_t kFrameBits = kHit | kMiss | kOccluded;

map::OccupancyGrid initialGrid(const map::Bounds& bounds, double resolution_m,
                               UnknownPolicy policy) {
  map::OccupancyGrid grid(bounds, resolution_m);
  if (policy == UnknownPolicy::kOccupied) {
    const Vec3i& n = grid.size();
    for (int k = 0; k < n.z(); ++k)
      for (int j = 0; j < n.y(); ++j)
        for (int i = 0; i < n.x(); ++i) grid.set(Vec3i(i, j, k), true);
  }
  return grid;
}

// Voxels needed to cover `metres`, ignoring floating-point noise (0.2 / 0.2 -> 1).
int voxelsFor(double metres, double resolution_m) {
  return static_cast<int>(std::ceil(metres / resolution_m - 1e-9));
}

// Clips the segment a + t (b - a), t in [0, 1], to the bounds. False when nothing is left.
bool clipSegment(const map::Bounds& bounds, const Vec3& a, const Vec3& b, Vec3* ca, Vec3* cb) {
  double t0 = 0.0, t1 = 1.0;
  const Vec3 d = b - a;
  for (int ax = 0; ax < 3; ++ax) {
    if (d[ax] == 0.0) {
      if (a[ax] < bounds.min[ax] || a[ax] > bounds.max[ax]) return false;
      continue;
    }
    double s0 = (bounds.min[ax] - a[ax]) / d[ax];
    double s1 = (bounds.max[ax] - a[ax]) / d[ax];
    if (s0 > s1) std::swap(s0, s1);
    t0 = std::max(t0, s0);
    t1 = std::min(t1, s1);
    if (t0 > t1) return false;
  }
  *ca = a + t0 * d;
  *cb = a + t1 * d;
  // Rounding may leave a clipped end a hair outside; pull it onto the bounds.
  *ca = ca->cwiseMax(bounds.min).cwiseMin(bounds.max);
  *cb = cb->cwiseMax(bounds.min).cwiseMin(bounds.max);
  return true;
}

Vec3i indexOf(std::size_t lin, const Vec3i& n) {
  return Vec3i(static_cast<int>(lin % n.x()), static_cast<int>((lin / n.x()) % n.y()),
               static_cast<int>(lin / (static_cast<std::size_t>(n.x()) * n.y())));
}

void growBox(std::optional<VoxelBox>* box, const Vec3i& idx) {
  if (!box->has_value()) {
    *box = VoxelBox{idx, idx};
    return;
  }
  (*box)->lo = (*box)->lo.cwiseMin(idx);
  (*box)->hi = (*box)->hi.cwiseMax(idx);
}

}  // namespace

FusedMap::FusedMap(const map::Bounds& bounds, double resolution_m, const FusedMapOptions& options)
    : options_(options),
      esdf_(initialGrid(bounds, resolution_m, options.unknown_policy)),
      inflated_(bounds, resolution_m) {
  const auto& o = options;
  SP_CHECK(o.hit_log_odds > 0.0 && o.miss_log_odds < 0.0,
           "hit log-odds {} must be > 0 and miss log-odds {} < 0", o.hit_log_odds, o.miss_log_odds);
  SP_CHECK(o.min_log_odds < 0.0 && o.max_log_odds > 0.0,
           "log-odds clamp [{}, {}] must contain 0 strictly", o.min_log_odds, o.max_log_odds);
  SP_CHECK(o.occupied_threshold_log_odds > 0.0 && o.occupied_threshold_log_odds <= o.max_log_odds,
           "occupied threshold {} must be in (0, max log-odds {}]", o.occupied_threshold_log_odds,
           o.max_log_odds);
  SP_CHECK(std::isfinite(o.occupied_clear_radius_m) && o.occupied_clear_radius_m >= 0.0,
           "occupied clear radius {} m must be >= 0", o.occupied_clear_radius_m);
  SP_CHECK(o.pixel_stride >= 1, "pixel stride {} must be >= 1", o.pixel_stride);
  SP_CHECK(std::isfinite(o.esdf_margin_m) && o.esdf_margin_m >= 0.0,
           "ESDF margin {} m must be >= 0", o.esdf_margin_m);
  SP_CHECK(std::isfinite(o.inflation_m) && o.inflation_m >= 0.0, "inflation {} m must be >= 0",
           o.inflation_m);
  inflation_voxels_ = voxelsFor(o.inflation_m, resolution_m);
  margin_voxels_ = std::max(voxelsFor(o.esdf_margin_m, resolution_m), 2 * inflation_voxels_);
  const std::size_t n = esdf_.grid().voxelCount();
  log_odds_.assign(n, 0.0f);
  flags_.assign(n, 0);
  hit_boxes_.assign(n, map::SubBox{});
  refreshInflated(Vec3i::Zero(), esdf_.grid().size() - Vec3i::Ones());
}

void FusedMap::integrate(const DepthImage& image) {
  fuseFrame(image);
  updateDistanceField();
}

void FusedMap::markVoxel(std::size_t linear, std::uint8_t bit) {
  std::uint8_t& f = flags_[linear];
  if ((f & kFrameBits) == 0) touched_.push_back(static_cast<std::uint32_t>(linear));
  f |= bit;
}

void FusedMap::fuseFrame(const DepthImage& image) {
  SP_CHECK(image.width_px > 0 && image.height_px > 0 &&
               image.depth_m.size() == static_cast<std::size_t>(image.width_px) * image.height_px,
           "depth image {}x{} holds {} values", image.width_px, image.height_px,
           image.depth_m.size());
  SP_CHECK(image.position.allFinite() && image.max_range_m > 0.0,
           "depth image pose or max range {} m invalid", image.max_range_m);
  map::OccupancyGrid& grid = esdf_.mutableGrid();
  const map::Bounds& bounds = grid.bounds();
  // Nudge around a hit point so a hit on a voxel face lands in the voxel behind the face.
  const double eps = 1e-4 * grid.resolution();
  const Vec3& o = image.position;
  const double range = image.max_range_m;
  const int stride = options_.pixel_stride;
  const float occ_thr = static_cast<float>(options_.occupied_threshold_log_odds);
  const double clear_r2 = options_.occupied_clear_radius_m * options_.occupied_clear_radius_m;
  std::uint64_t visits = 0;
  Vec3 dir;
  // The last two distinct voxels the free part of the current ray visited: the voxel the ray
  // came from into its hit voxel (the occluded layer lies across that face).
  Vec3i last(-1, -1, -1), before_last(-1, -1, -1);
  const auto visit = [&](const Vec3i& idx) {
    ++visits;
    before_last = last;
    last = idx;
    if (!grid.inside(idx)) return true;
    const std::size_t lin = grid.linear(idx);
    // Most visits repeat a voxel an earlier ray of this frame already marked (hits win anyway).
    if ((flags_[lin] & (kHit | kMiss)) != 0) return true;
    if (log_odds_[lin] >= occ_thr) {
      // Believed occupied: only a ray through the centre's neighbourhood counts as a miss.
      const Vec3 rel = grid.toCenter(idx) - o;
      const double along = rel.dot(dir);
      if (rel.squaredNorm() - along * along > clear_r2) return true;
    }
    markVoxel(lin, kMiss);
    return true;
  };
  // One std::function for all rays (a temporary per call would allocate per ray).
  const std::function<bool(const Vec3i&)> visit_fn = visit;
  for (int v = 0; v < image.height_px; v += stride) {
    for (int u = 0; u < image.width_px; u += stride) {
      const double d = image.depth(u, v);
      if (std::isnan(d)) continue;  // a dropout: no return, no evidence along the ray
      ++stats_.rays;
      dir = image.rayWorld(u, v);
      const bool hit = std::isfinite(d) && d <= range;
      const double len = hit ? std::max(0.0, d) : range;
      const double free_len = hit ? len - eps : len;
      Vec3 a, b;
      last = before_last = Vec3i(-1, -1, -1);
      if (free_len > 0.0 && clipSegment(bounds, o, o + free_len * dir, &a, &b)) {
        map::traverse(grid, a, b, visit_fn);
      }
      if (hit) {
        const Vec3 p = o + (len + eps) * dir;
        if (bounds.contains(p)) {
          const Vec3i idx = grid.toIndex(p);
          if (grid.inside(idx)) {
            const std::size_t lin = grid.linear(idx);
            markVoxel(lin, kHit);
            // The hit point itself (not the nudged one) in the voxel's own coordinates.
            const Vec3 corner = grid.toCenter(idx) - Vec3::Constant(0.5 * grid.resolution());
            hit_boxes_[lin].add((o + len * dir - corner) / grid.resolution());
            if (options_.occluded_layer) {
              // The ray entered the hit voxel from `from` (a face neighbour: the traversal steps
              // one axis at a time); the voxel across the opposite face is hidden behind it.
              const Vec3i from = last == idx ? before_last : last;
              const Vec3i step = idx - from;
              const Vec3i behind = idx + step;
              if (step.cwiseAbs().sum() == 1 && grid.inside(behind)) {
                const std::size_t lin = grid.linear(behind);
                if ((flags_[lin] & (kObserved | kFrameBits)) == 0) markVoxel(lin, kOccluded);
              }
              occludeColumn(idx);
            }
          }
        }
      }
    }
  }
  stats_.voxel_visits += visits;
  applyMarks();
  ++stats_.frames;
}

void FusedMap::occludeColumn(const Vec3i& hit) {
  // Up and down from the hit voxel, every never-observed voxel until the first observed one (or
  // one an earlier frame already put in the layer, whose column is done).
  const map::OccupancyGrid& grid = esdf_.grid();
  const std::uint8_t* occ = grid.data().data();
  for (const int dz : {1, -1}) {
    for (Vec3i v(hit.x(), hit.y(), hit.z() + dz); grid.inside(v); v.z() += dz) {
      const std::size_t lin = grid.linear(v);
      if ((flags_[lin] & (kObserved | kFrameBits)) != 0 || occ[lin] != 0) break;
      markVoxel(lin, kOccluded);
    }
  }
}

void FusedMap::markFree(const Vec3& center, double radius_m) {
  SP_CHECK(center.allFinite() && std::isfinite(radius_m) && radius_m >= 0.0,
           "free sphere centre or radius {} m invalid", radius_m);
  const map::OccupancyGrid& grid = esdf_.grid();
  const Vec3i lo = grid.toIndex(center - Vec3::Constant(radius_m)).cwiseMax(Vec3i::Zero());
  const Vec3i hi =
      grid.toIndex(center + Vec3::Constant(radius_m)).cwiseMin(grid.size() - Vec3i::Ones());
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const Vec3i idx(i, j, k);
        if ((grid.toCenter(idx) - center).norm() <= radius_m) markVoxel(grid.linear(idx), kMiss);
      }
  applyMarks();
}

void FusedMap::applyMarks() {
  map::OccupancyGrid& grid = esdf_.mutableGrid();
  const Vec3i& n = grid.size();
  const std::uint8_t* occ = grid.data().data();
  std::uint64_t updates = 0;
  for (const std::uint32_t lin : touched_) {
    const std::uint8_t f = flags_[lin];
    // Only occluded (never observed, behind a hit): occupied in the binary view, still unknown,
    // no log-odds; the first ray that observes it decides (a miss frees it).
    const bool occluded_only = (f & (kHit | kMiss)) == 0;
    bool now = true;
    if (occluded_only) {
      flags_[lin] = 0;
    } else {
      double l0 = log_odds_[lin];
      double delta = options_.miss_log_odds;
      if ((f & kHit) != 0) {
        delta = options_.hit_log_odds;
        if (options_.hit_overrides_free) l0 = std::max(l0, 0.0);
      }
      const float l =
          static_cast<float>(std::clamp(l0 + delta, options_.min_log_odds, options_.max_log_odds));
      log_odds_[lin] = l;
      flags_[lin] = kObserved;
      now = l >= options_.occupied_threshold_log_odds;
      if (!now) hit_boxes_[lin] = map::SubBox{};  // a free voxel holds no hit
      ++updates;
    }
    if ((occ[lin] != 0) != now) {
      const Vec3i idx = indexOf(lin, n);
      grid.set(idx, now);
      growBox(&pending_box_, idx);
      ++stats_.voxels_changed;
      if (occluded_only) ++stats_.occluded_voxels;
    }
  }
  stats_.voxel_updates += updates;
  touched_.clear();
}

void FusedMap::updateDistanceField() {
  if (!pending_box_) return;
  const VoxelBox box = *pending_box_;
  pending_box_.reset();
  esdf_.updateBox(box.lo, box.hi, margin_voxels_);
  const Vec3i top = esdf_.grid().size() - Vec3i::Ones();
  const Vec3i glo = (box.lo.array() - margin_voxels_).max(0);
  const Vec3i ghi = (box.hi.array() + margin_voxels_).min(top.array());
  stats_.esdf_voxels += static_cast<std::uint64_t>((ghi - glo + Vec3i::Ones()).prod());
  ++stats_.esdf_updates;
  refreshInflated((box.lo.array() - inflation_voxels_).max(0),
                  (box.hi.array() + inflation_voxels_).min(top.array()));
  last_box_ = box;
}

void FusedMap::refreshInflated(const Vec3i& lo, const Vec3i& hi) {
  // Centres within inflation_m of an occupied voxel centre (the ESDF value), with a little slack
  // for the float field.
  const double limit = options_.inflation_m + 1e-4 * esdf_.grid().resolution();
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const Vec3i idx(i, j, k);
        inflated_.set(idx, esdf_.voxelDistance(idx) <= limit);
      }
}

VoxelState FusedMap::state(const Vec3i& idx) const {
  const auto& grid = esdf_.grid();
  if (!grid.inside(idx)) return VoxelState::kOccupied;
  const std::size_t lin = grid.linear(idx);
  if ((flags_[lin] & kObserved) == 0) return VoxelState::kUnknown;
  return log_odds_[lin] >= options_.occupied_threshold_log_odds ? VoxelState::kOccupied
                                                                : VoxelState::kFree;
}

VoxelState FusedMap::stateAt(const Vec3& p) const {
  const auto& grid = esdf_.grid();
  if (!grid.bounds().contains(p)) return VoxelState::kOccupied;
  return state(grid.toIndex(p));
}

double FusedMap::logOdds(const Vec3i& idx) const {
  const auto& grid = esdf_.grid();
  SP_CHECK(grid.inside(idx), "voxel ({}, {}, {}) outside grid {}x{}x{}", idx.x(), idx.y(), idx.z(),
           grid.size().x(), grid.size().y(), grid.size().z());
  return log_odds_[grid.linear(idx)];
}

}  // namespace swarmplan::perception
