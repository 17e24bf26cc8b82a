#include "swarmplan/map/raycast.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>
#include <vector>

#include "swarmplan/common/check.h"
#include "swarmplan/common/rng.h"

namespace swarmplan::map {
namespace {

using Key = std::tuple<int, int, int>;
Key key(const Vec3i& v) { return {v.x(), v.y(), v.z()}; }

OccupancyGrid randomGrid(Rng& rng, double fill) {
  Bounds b;
  b.min = Vec3(-1.0, 0.5, 0.0);
  b.max = Vec3(2.0, 3.0, 1.5);  // 12 x 10 x 6 voxels at 0.25 m
  OccupancyGrid grid(b, 0.25);
  for (int k = 0; k < grid.size().z(); ++k)
    for (int j = 0; j < grid.size().y(); ++j)
      for (int i = 0; i < grid.size().x(); ++i)
        if (rng.bernoulli(fill)) grid.set(Vec3i(i, j, k), true);
  return grid;
}

Vec3 randomPoint(Rng& rng, const Bounds& b, double pad) {
  return Vec3(rng.uniform(b.min.x() - pad, b.max.x() + pad),
              rng.uniform(b.min.y() - pad, b.max.y() + pad),
              rng.uniform(b.min.z() - pad, b.max.z() + pad));
}

// Length of the part of segment a->b inside voxel idx (slab clipping), negative if disjoint.
double overlapLength(const OccupancyGrid& grid, const Vec3& a, const Vec3& b, const Vec3i& idx) {
  const Vec3 lo = grid.bounds().min + idx.cast<double>() * grid.resolution();
  const Vec3 hi = lo + Vec3::Constant(grid.resolution());
  double t0 = 0.0, t1 = 1.0;
  for (int ax = 0; ax < 3; ++ax) {
    const double d = b[ax] - a[ax];
    if (d == 0.0) {
      if (a[ax] < lo[ax] || a[ax] > hi[ax]) return -1.0;
      continue;
    }
    double ta = (lo[ax] - a[ax]) / d, tb = (hi[ax] - a[ax]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return (t1 - t0) * (b - a).norm();
}

std::vector<Vec3i> collect(const OccupancyGrid& grid, const Vec3& a, const Vec3& b) {
  std::vector<Vec3i> out;
  EXPECT_TRUE(traverse(grid, a, b, [&](const Vec3i& v) {
    out.push_back(v);
    return true;
  }));
  return out;
}

TEST(Raycast, TraverseMatchesDenseSampling) {
  Rng rng(11);
  const OccupancyGrid grid = randomGrid(rng, 0.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 a = randomPoint(rng, grid.bounds(), 0.4);
    const Vec3 b = trial % 10 == 0 ? a : randomPoint(rng, grid.bounds(), 0.4);
    const std::vector<Vec3i> cells = collect(grid, a, b);
    ASSERT_FALSE(cells.empty());
    EXPECT_EQ(cells.front(), grid.toIndex(a));
    EXPECT_EQ(cells.back(), grid.toIndex(b));
    std::set<Key> visited;
    for (std::size_t n = 0; n < cells.size(); ++n) {
      visited.insert(key(cells[n]));
      // Every visited voxel really touches the segment.
      EXPECT_GT(overlapLength(grid, a, b, cells[n]), -1e-9) << "trial " << trial;
      if (n == 0) continue;
      const Vec3i step = cells[n] - cells[n - 1];
      ASSERT_EQ(step.cwiseAbs().sum(), 1) << "gap at trial " << trial;  // face neighbours
      int ax = 0;
      step.cwiseAbs().maxCoeff(&ax);
      EXPECT_GT(step[ax] * (b[ax] - a[ax]), 0.0) << "not monotone along the ray";
    }
    EXPECT_EQ(visited.size(), cells.size()) << "a voxel was visited twice";
    const int samples = 4000;
    for (int s = 0; s <= samples; ++s) {
      const Vec3 p = a + (b - a) * (static_cast<double>(s) / samples);
      EXPECT_TRUE(visited.count(key(grid.toIndex(p)))) << "trial " << trial << " sample " << s;
    }
  }
}

TEST(Raycast, LineOfSightAgreesWithDenseSampling) {
  Rng rng(5);
  int blocked = 0, clear = 0;
  for (int map = 0; map < 5; ++map) {
    const OccupancyGrid grid = randomGrid(rng, 0.04);
    for (int trial = 0; trial < 100; ++trial) {
      const Vec3 a = randomPoint(rng, grid.bounds(), 0.1);
      const Vec3 b = randomPoint(rng, grid.bounds(), 0.1);
      const int samples = 20000;
      const double spacing = (b - a).norm() / samples;
      bool dense_clear = true;
      for (int s = 0; s <= samples && dense_clear; ++s) {
        dense_clear = !grid.occupiedAt(a + (b - a) * (static_cast<double>(s) / samples));
      }
      const bool los = lineOfSight(grid, a, b);
      if (los != dense_clear) {
        // Only a corner clipped by less than the sample spacing may escape the sampling.
        ASSERT_FALSE(los);
        traverse(grid, a, b, [&](const Vec3i& v) {
          if (!grid.occupied(v)) return true;
          EXPECT_LT(overlapLength(grid, a, b, v), 2.0 * spacing);
          return false;
        });
      }
      (los ? clear : blocked)++;
    }
  }
  EXPECT_GT(blocked, 50);  // the random maps exercise both answers
  EXPECT_GT(clear, 50);
}

TEST(Raycast, DegenerateAndAxisAlignedSegments) {
  Rng rng(1);
  const OccupancyGrid grid = randomGrid(rng, 0.0);
  const Vec3 p(0.1, 1.1, 0.6);
  EXPECT_EQ(collect(grid, p, p).size(), 1u);
  // Along x on a voxel boundary plane in y (y = 1.0 is a grid line).
  const std::vector<Vec3i> xs = collect(grid, Vec3(-0.9, 1.0, 0.1), Vec3(1.9, 1.0, 0.1));
  ASSERT_EQ(xs.size(), 12u);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(xs[i], Vec3i(i, 2, 0));
  const std::vector<Vec3i> zs = collect(grid, Vec3(0.1, 1.1, 1.4), Vec3(0.1, 1.1, 0.05));
  ASSERT_EQ(zs.size(), 6u);
  EXPECT_EQ(zs.front(), Vec3i(4, 2, 5));
  EXPECT_EQ(zs.back(), Vec3i(4, 2, 0));
  // Early stop is reported.
  int count = 0;
  EXPECT_FALSE(traverse(grid, Vec3(-0.9, 1.0, 0.1), Vec3(1.9, 1.0, 0.1),
                        [&](const Vec3i&) { return ++count < 3; }));
  EXPECT_EQ(count, 3);
  EXPECT_THROW(lineOfSight(grid, Vec3(std::nan(""), 0, 0), p), UsageError);
}

TEST(Raycast, SegmentsLeavingTheGridAreBlocked) {
  Rng rng(1);
  const OccupancyGrid grid = randomGrid(rng, 0.0);
  EXPECT_TRUE(lineOfSight(grid, Vec3(-0.9, 0.6, 0.1), Vec3(1.9, 2.9, 1.4)));
  EXPECT_FALSE(lineOfSight(grid, Vec3(0.0, 1.0, 0.5), Vec3(0.0, 1.0, 1.6)));
  EXPECT_FALSE(lineOfSight(grid, Vec3(-1.5, 1.0, 0.5), Vec3(0.0, 1.0, 0.5)));
  // Absurdly far endpoints saturate instead of overflowing; the first outside voxel stops it.
  EXPECT_FALSE(lineOfSight(grid, Vec3(0.0, 1.0, 0.5), Vec3(1e12, -3e11, 7e13)));
}

TEST(Raycast, CastRayHitPoint) {
  Rng rng(1);
  OccupancyGrid grid = randomGrid(rng, 0.0);
  grid.set(Vec3i(8, 2, 1), true);  // x in [1.0, 1.25], y in [1.0, 1.25], z in [0.25, 0.5]
  const Vec3 origin(-0.5, 1.1, 0.3);
  auto hit = castRay(grid, origin, Vec3(2.0, 0.0, 0.0), 10.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->x(), 1.0, 1e-12);
  EXPECT_NEAR(hit->y(), 1.1, 1e-12);
  EXPECT_FALSE(castRay(grid, origin, Vec3(1.0, 0.0, 0.0), 1.4).has_value());
  // Missing the voxel, the ray leaves the grid through the x = 2 face.
  hit = castRay(grid, Vec3(-0.5, 2.0, 0.3), Vec3(1.0, 0.0, 0.0), 10.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->x(), 2.0, 1e-12);
  // Diagonal ray: the hit lies on the voxel's surface and everything before it is free.
  const Vec3 o2(-0.8, 2.8, 1.3);
  const Vec3 target = grid.toCenter(Vec3i(8, 2, 1));
  hit = castRay(grid, o2, target - o2, 10.0);
  ASSERT_TRUE(hit.has_value());
  const Vec3 lo(1.0, 1.0, 0.25), hi(1.25, 1.25, 0.5);
  EXPECT_TRUE(((hit->array() >= lo.array() - 1e-9) && (hit->array() <= hi.array() + 1e-9)).all());
  const double d = (hi - *hit).cwiseMin(*hit - lo).minCoeff();
  EXPECT_NEAR(d, 0.0, 1e-9);
  EXPECT_TRUE(lineOfSight(grid, o2, o2 + (*hit - o2) * 0.999));
  // Origin inside an occupied voxel or outside the grid: hit at the origin.
  EXPECT_TRUE(castRay(grid, target, Vec3(0, 0, 1), 1.0)->isApprox(target));
  EXPECT_THROW(castRay(grid, origin, Vec3::Zero(), 1.0), UsageError);
}

}  // namespace
}  // namespace swarmplan::map
