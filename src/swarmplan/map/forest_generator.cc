#include "swarmplan/map/forest_generator.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "swarmplan/common/rng.h"

namespace swarmplan::map {
namespace {

// Horizontal footprint: a rectangle (half extents) or a disc (radius, half = 0).
struct Footprint {
  Vec2 center = Vec2::Zero();
  Vec2 half = Vec2::Zero();
  double radius_m = 0.0;
};

// Signed distance from point p to a rectangle of half extents `half` around c.
double rectSignedDistance(const Vec2& p, const Vec2& c, const Vec2& half) {
  const Vec2 q = (p - c).cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Signed horizontal gap between two footprints (negative when they overlap). A footprint is the
// Minkowski sum of a rectangle and a disc, so the gap is the distance between centre and
// the summed rectangle minus the summed radii; exact for rect-rect, rect-disc and disc-disc.
double gap(const Footprint& a, const Footprint& b) {
  return rectSignedDistance(a.center, b.center, a.half + b.half) - a.radius_m - b.radius_m;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw GenerationError("forest generator: " + what);
}

void validate(const Bounds& bounds, const ForestOptions& o) {
  require(bounds.min.allFinite() && bounds.max.allFinite() && (bounds.size().array() > 0.0).all(),
          "bounds must be finite and non-empty");
  require(o.num_boxes >= 0 && o.num_cylinders >= 0,
          fmt::format("num_boxes ({}) and num_cylinders ({}) must be >= 0", o.num_boxes,
                      o.num_cylinders));
  require(o.box_side_min_m > 0.0 && o.box_side_min_m <= o.box_side_max_m,
          fmt::format("need 0 < box_side_min_m ({}) <= box_side_max_m ({})", o.box_side_min_m,
                      o.box_side_max_m));
  require(o.cylinder_radius_min_m > 0.0 && o.cylinder_radius_min_m <= o.cylinder_radius_max_m,
          fmt::format("need 0 < cylinder_radius_min_m ({}) <= cylinder_radius_max_m ({})",
                      o.cylinder_radius_min_m, o.cylinder_radius_max_m));
  if (o.height_min_m >= 0.0) {
    require(o.height_min_m > 0.0 && o.height_min_m <= o.height_max_m,
            fmt::format("need 0 < height_min_m ({}) <= height_max_m ({}), or height_min_m < 0 "
                        "for full height",
                        o.height_min_m, o.height_max_m));
  }
  require(o.clear_radius_m >= 0.0 && o.min_gap_m >= 0.0,
          fmt::format("clear_radius_m ({}) and min_gap_m ({}) must be >= 0", o.clear_radius_m,
                      o.min_gap_m));
  require(o.max_attempts_per_obstacle >= 1,
          fmt::format("max_attempts_per_obstacle ({}) must be >= 1", o.max_attempts_per_obstacle));
  const Vec3 extent = bounds.size();
  const double narrow = std::min(extent.x(), extent.y());
  require((o.num_boxes == 0 || o.box_side_min_m <= narrow) &&
              (o.num_cylinders == 0 || 2.0 * o.cylinder_radius_min_m <= narrow),
          fmt::format("obstacles (box side >= {} m, cylinder diameter >= {} m) cannot fit in the "
                      "{} x {} m area",
                      o.box_side_min_m, 2.0 * o.cylinder_radius_min_m, extent.x(), extent.y()));
}

}  // namespace

std::vector<Obstacle> generateForest(const Bounds& bounds, const ForestOptions& options,
                                     const std::vector<Vec3>& clear_points, std::uint64_t seed) {
  validate(bounds, options);
  Rng rng(seed);
  std::vector<Footprint> placed;
  std::vector<Obstacle> out;
  placed.reserve(options.num_boxes + options.num_cylinders);
  out.reserve(placed.capacity());

  const bool full_height = options.height_min_m < 0.0;
  const int total = options.num_boxes + options.num_cylinders;
  for (int n = 0; n < total; ++n) {
    const bool is_box = n < options.num_boxes;
    bool ok = false;
    for (int attempt = 0; attempt < options.max_attempts_per_obstacle && !ok; ++attempt) {
      // Fixed draw order per attempt: size (box: 2 draws, cylinder: 1), height (1 draw if given),
      // centre (2 draws).
      Footprint fp;
      if (is_box) {
        fp.half.x() = 0.5 * rng.uniform(options.box_side_min_m, options.box_side_max_m);
        fp.half.y() = 0.5 * rng.uniform(options.box_side_min_m, options.box_side_max_m);
      } else {
        fp.radius_m = rng.uniform(options.cylinder_radius_min_m, options.cylinder_radius_max_m);
      }
      const double top =
          full_height
              ? bounds.max.z()
              : std::min(bounds.max.z(),
                         bounds.min.z() + rng.uniform(options.height_min_m, options.height_max_m));
      const Vec2 reach = fp.half + Vec2::Constant(fp.radius_m);
      const Vec2 lo = bounds.min.head<2>() + reach;
      const Vec2 hi = bounds.max.head<2>() - reach;
      fp.center = Vec2(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()));
      if ((lo.array() > hi.array()).any()) continue;  // this size does not fit the area

      ok = std::all_of(clear_points.begin(), clear_points.end(), [&](const Vec3& c) {
        return rectSignedDistance(c.head<2>(), fp.center, fp.half) - fp.radius_m >=
               options.clear_radius_m;
      });
      ok = ok && std::all_of(placed.begin(), placed.end(), [&](const Footprint& other) {
             return gap(fp, other) >= options.min_gap_m;
           });
      if (!ok) continue;
      placed.push_back(fp);
      if (is_box) {
        Box b;
        b.min = Vec3(fp.center.x() - fp.half.x(), fp.center.y() - fp.half.y(), bounds.min.z());
        b.max = Vec3(fp.center.x() + fp.half.x(), fp.center.y() + fp.half.y(), top);
        out.emplace_back(b);
      } else {
        Cylinder c;
        c.center = fp.center;
        c.radius_m = fp.radius_m;
        c.z_min_m = bounds.min.z();
        c.z_max_m = top;
        out.emplace_back(c);
      }
    }
    if (!ok) {
      const Vec3 extent = bounds.size();
      const std::string what =
          is_box ? fmt::format("placed {} of {} boxes", n, options.num_boxes)
                 : fmt::format("placed all {} boxes but {} of {} cylinders", options.num_boxes,
                               n - options.num_boxes, options.num_cylinders);
      throw GenerationError(fmt::format(
          "forest generator: {}; the next one found no spot in {} attempts (area {} x {} m, "
          "min_gap_m {}, clear_radius_m {} around {} clear points); lower "
          "map.generator.num_boxes / num_cylinders or min_gap_m",
          what, options.max_attempts_per_obstacle, extent.x(), extent.y(), options.min_gap_m,
          options.clear_radius_m, clear_points.size()));
    }
  }
  return out;
}

}  // namespace swarmplan::map
