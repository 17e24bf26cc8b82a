#include "swarmplan/map/forest_generator.h"

#include <gtest/gtest.h>

#include <string>

#include "swarmplan/map/map_json.h"

namespace swarmplan::map {
namespace {

Bounds paperBounds() {
  Bounds b;
  b.min = Vec3(-20.0, -15.0, 0.0);
  b.max = Vec3(20.0, 15.0, 2.0);
  return b;
}

WorldMap forest(std::uint64_t seed, const ForestOptions& options, const std::vector<Vec3>& clear) {
  WorldMap w;
  w.bounds = paperBounds();
  w.obstacles = generateForest(w.bounds, options, clear, seed);
  return w;
}

// Horizontal footprint extents of an obstacle, as a rectangle or a disc.
double horizontalGap(const Obstacle& a, const Obstacle& b) {
  // Brute force: sample a's footprint boundary densely, take the minimum horizontal signed
  // distance to b's footprint at mid height.
  const Box ba = boundingBox(a);
  const double z = 0.5 * (ba.min.z() + ba.max.z());
  double best = 1e9;
  const int n = 256;
  for (int s = 0; s < n; ++s) {
    Vec3 p;
    if (const auto* c = std::get_if<Cylinder>(&a)) {
      const double th = 2.0 * M_PI * s / n;
      p = Vec3(c->center.x() + c->radius_m * std::cos(th),
               c->center.y() + c->radius_m * std::sin(th), z);
    } else {
      const double f = static_cast<double>(s % (n / 4)) / (n / 4);
      const Vec3 lo = ba.min, hi = ba.max;
      switch (s / (n / 4)) {
        case 0:
          p = Vec3(lo.x() + f * (hi.x() - lo.x()), lo.y(), z);
          break;
        case 1:
          p = Vec3(hi.x(), lo.y() + f * (hi.y() - lo.y()), z);
          break;
        case 2:
          p = Vec3(hi.x() - f * (hi.x() - lo.x()), hi.y(), z);
          break;
        default:
          p = Vec3(lo.x(), hi.y() - f * (hi.y() - lo.y()), z);
          break;
      }
    }
    best = std::min(best, signedDistance(b, p));
  }
  return best;
}

TEST(Forest, SameSeedSameMapDifferentSeedDifferentMap) {
  const ForestOptions options;
  const std::vector<Vec3> clear{Vec3(-18, 0, 1), Vec3(18, 0, 1)};
  const std::string a = toJson(forest(1, options, clear)).dump();
  EXPECT_EQ(a, toJson(forest(1, options, clear)).dump());
  EXPECT_NE(a, toJson(forest(2, options, clear)).dump());
}

TEST(Forest, CountsShapesAndBounds) {
  ForestOptions options;
  const WorldMap w = forest(3, options, {});
  ASSERT_EQ(w.obstacles.size(), 150u);
  for (std::size_t n = 0; n < w.obstacles.size(); ++n) {
    const Obstacle& o = w.obstacles[n];
    EXPECT_EQ(std::holds_alternative<Box>(o), n < 100u);
    const Box bb = boundingBox(o);
    EXPECT_TRUE(w.bounds.contains(bb.min) && w.bounds.contains(bb.max));
    EXPECT_DOUBLE_EQ(bb.min.z(), 0.0);
    EXPECT_DOUBLE_EQ(bb.max.z(), 2.0);  // full height by default
    if (const auto* b = std::get_if<Box>(&o)) {
      const Vec3 s = b->max - b->min;
      EXPECT_GE(s.x(), options.box_side_min_m);
      EXPECT_LE(s.y(), options.box_side_max_m);
    } else {
      const double r = std::get<Cylinder>(o).radius_m;
      EXPECT_GE(r, options.cylinder_radius_min_m);
      EXPECT_LE(r, options.cylinder_radius_max_m);
    }
  }
  options.height_min_m = 0.5;
  options.height_max_m = 1.0;
  for (const auto& o : forest(3, options, {}).obstacles) {
    EXPECT_GE(boundingBox(o).max.z(), 0.5);
    EXPECT_LE(boundingBox(o).max.z(), 1.0);
  }
}

TEST(Forest, ClearZonesAndMinimumGapRespected) {
  ForestOptions options;
  options.num_boxes = 120;
  options.num_cylinders = 80;
  options.clear_radius_m = 2.0;
  options.min_gap_m = 0.8;
  const std::vector<Vec3> clear{Vec3(-18, -10, 1), Vec3(0, 0, 0.3), Vec3(15, 12, 1.9)};
  const WorldMap w = forest(7, options, clear);
  for (const auto& o : w.obstacles) {
    for (const Vec3& c : clear) {
      // Horizontal distance: evaluate at a height inside the obstacle.
      EXPECT_GE(signedDistance(o, Vec3(c.x(), c.y(), 1.0)), options.clear_radius_m - 1e-9);
    }
  }
  for (std::size_t a = 0; a < w.obstacles.size(); ++a) {
    for (std::size_t b = a + 1; b < w.obstacles.size(); ++b) {
      // Quick reject far pairs, then the boundary sampling (which overestimates by < 1 cm).
      const Box ba = boundingBox(w.obstacles[a]), bb = boundingBox(w.obstacles[b]);
      const Vec2 d = (0.5 * (ba.min + ba.max) - 0.5 * (bb.min + bb.max)).head<2>();
      if (d.norm() > 5.0) continue;
      EXPECT_GE(horizontalGap(w.obstacles[a], w.obstacles[b]), options.min_gap_m - 1e-9)
          << a << " " << b;
    }
  }
}

TEST(Forest, ImpossibleRequestsThrow) {
  const Bounds b = paperBounds();
  ForestOptions crowded;
  crowded.num_boxes = 5000;
  try {
    generateForest(b, crowded, {}, 1);
    FAIL() << "expected GenerationError";
  } catch (const GenerationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("of 5000 boxes"), std::string::npos) << msg;
    EXPECT_NE(msg.find("num_boxes"), std::string::npos) << msg;
  }
  ForestOptions bad;
  bad.box_side_min_m = 2.0;
  bad.box_side_max_m = 1.0;
  EXPECT_THROW(generateForest(b, bad, {}, 1), GenerationError);
  bad = ForestOptions();
  bad.num_cylinders = -1;
  EXPECT_THROW(generateForest(b, bad, {}, 1), GenerationError);
  bad = ForestOptions();
  bad.height_min_m = 1.5;
  bad.height_max_m = 1.0;
  EXPECT_THROW(generateForest(b, bad, {}, 1), GenerationError);
  // Clear zone covering the whole area: nothing can be placed.
  bad = ForestOptions();
  bad.clear_radius_m = 100.0;
  EXPECT_THROW(generateForest(b, bad, {Vec3::Zero()}, 1), GenerationError);
  bad = ForestOptions();
  bad.box_side_min_m = 40.0;
  bad.box_side_max_m = 50.0;
  EXPECT_THROW(generateForest(b, bad, {}, 1), GenerationError);
}

}  // namespace
}  // namespace swarmplan::map
