#include "swarmplan/map/esdf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "swarmplan/common/check.h"
#include "swarmplan/common/rng.h"

namespace swarmplan::map {
namespace {

OccupancyGrid randomGrid(Rng& rng, const Vec3i& size, double res, double fill) {
  Bounds b;
  b.min = Vec3(-1.0, 2.0, 0.5);
  b.max = b.min + size.cast<double>() * res;
  OccupancyGrid grid(b, res);
  EXPECT_EQ(grid.size(), size);
  for (int k = 0; k < size.z(); ++k)
    for (int j = 0; j < size.y(); ++j)
      for (int i = 0; i < size.x(); ++i)
        if (rng.bernoulli(fill)) grid.set(Vec3i(i, j, k), true);
  return grid;
}

// Signed value by definition: nearest occupied centre for free voxels, minus the nearest free
// centre for occupied ones (infinity when there is none).
double bruteForce(const OccupancyGrid& grid, const Vec3i& idx) {
  const bool self = grid.occupied(idx);
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < grid.size().z(); ++k)
    for (int j = 0; j < grid.size().y(); ++j)
      for (int i = 0; i < grid.size().x(); ++i)
        if (grid.occupied(Vec3i(i, j, k)) != self)
          best = std::min(best, (grid.toCenter(Vec3i(i, j, k)) - grid.toCenter(idx)).norm());
  return self ? -best : best;
}

void expectExact(const Esdf& esdf, const Vec3i& lo, const Vec3i& hi) {
  const OccupancyGrid& grid = esdf.grid();
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const Vec3i idx(i, j, k);
        const double expected = bruteForce(grid, idx);
        const double got = esdf.voxelDistance(idx);
        ASSERT_NEAR(got, expected, 1e-6 * std::max(1.0, std::abs(expected))) << idx.transpose();
        ASSERT_EQ(got < 0.0, grid.occupied(idx));
      }
}

TEST(Esdf, MatchesBruteForceOnRandomMaps) {
  Rng rng(3);
  const double fills[] = {0.01, 0.05, 0.2, 0.5, 0.9};
  for (double fill : fills) {
    for (int rep = 0; rep < 2; ++rep) {
      const OccupancyGrid grid = randomGrid(rng, Vec3i(12, 10, 6), 0.2, fill);
      const Esdf esdf(grid);
      expectExact(esdf, Vec3i::Zero(), grid.size() - Vec3i::Ones());
    }
  }
}

TEST(Esdf, FlatAndSingleVoxelGrids) {
  Rng rng(4);
  const Vec3i sizes[] = {Vec3i(9, 7, 1), Vec3i(1, 8, 5), Vec3i(13, 1, 1)};
  for (const Vec3i& s : sizes) {
    OccupancyGrid grid = randomGrid(rng, s, 0.5, 0.15);
    grid.set(Vec3i::Zero(), true);
    const Esdf esdf(grid);
    expectExact(esdf, Vec3i::Zero(), s - Vec3i::Ones());
  }
  // No obstacle at all: large, finite, positive everywhere.
  OccupancyGrid empty = randomGrid(rng, Vec3i(5, 4, 3), 0.1, 0.0);
  const Esdf free_esdf(empty);
  EXPECT_GT(free_esdf.voxelDistance(Vec3i(2, 2, 1)), 1e3);
  EXPECT_TRUE(std::isfinite(free_esdf.distance(Vec3(0, 0, 0))));
  EXPECT_THROW((void)free_esdf.voxelDistance(Vec3i(5, 0, 0)), UsageError);
}

TEST(Esdf, InterpolatesBetweenVoxelCentres) {
  Rng rng(8);
  const Esdf esdf(randomGrid(rng, Vec3i(12, 10, 6), 0.2, 0.1));
  const OccupancyGrid& grid = esdf.grid();
  for (int n = 0; n < 50; ++n) {
    const Vec3i idx(static_cast<int>(rng.uniformInt(0, 11)), static_cast<int>(rng.uniformInt(0, 9)),
                    static_cast<int>(rng.uniformInt(0, 5)));
    EXPECT_NEAR(esdf.distance(grid.toCenter(idx)), esdf.voxelDistance(idx), 1e-9);
  }
  // Midpoint between two centres along x is their average.
  const Vec3i a(3, 4, 2), b(4, 4, 2);
  const Vec3 mid = 0.5 * (grid.toCenter(a) + grid.toCenter(b));
  EXPECT_NEAR(esdf.distance(mid), 0.5 * (esdf.voxelDistance(a) + esdf.voxelDistance(b)), 1e-9);
}

TEST(Esdf, GradientMatchesCentralDifferences) {
  Rng rng(9);
  const Esdf esdf(randomGrid(rng, Vec3i(12, 10, 6), 0.2, 0.08));
  const OccupancyGrid& grid = esdf.grid();
  const double res = grid.resolution();
  const double h = 1e-5;
  int nonzero = 0;
  for (int n = 0; n < 300; ++n) {
    // A point of an interpolation cell with fractions in [0.1, 0.9]: p +- h stays in the cell.
    Vec3 p;
    for (int a = 0; a < 3; ++a) {
      const int cell = static_cast<int>(rng.uniformInt(0, grid.size()[a] - 2));
      p[a] = grid.bounds().min[a] + (cell + 0.5 + rng.uniform(0.1, 0.9)) * res;
    }
    Vec3 grad;
    const double value = esdf.distanceAndGradient(p, &grad);
    EXPECT_DOUBLE_EQ(value, esdf.distance(p));
    for (int a = 0; a < 3; ++a) {
      Vec3 dp = Vec3::Zero();
      dp[a] = h;
      const double fd = (esdf.distance(p + dp) - esdf.distance(p - dp)) / (2.0 * h);
      EXPECT_NEAR(grad[a], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "axis " << a;
    }
    nonzero += grad.norm() > 1e-3 ? 1 : 0;
  }
  EXPECT_GT(nonzero, 250);
}

TEST(Esdf, QueriesOutsideAreClamped) {
  Rng rng(10);
  const Esdf esdf(randomGrid(rng, Vec3i(12, 10, 6), 0.2, 0.1));
  const Bounds& b = esdf.grid().bounds();
  const Vec3 inside(0.13, 2.77, 0.91);
  Vec3 g_in, g_out;
  const double d_in = esdf.distanceAndGradient(inside, &g_in);
  // Below the min face in z and beyond the max face in x.
  const Vec3 outside(b.max.x() + 3.0, inside.y(), b.min.z() - 1.0);
  const Vec3 clamped(b.max.x() - 0.1, inside.y(), b.min.z() + 0.1);  // the outer centres
  const double d_out = esdf.distanceAndGradient(outside, &g_out);
  Vec3 g_c;
  EXPECT_NEAR(d_out, esdf.distanceAndGradient(clamped, &g_c), 1e-9);
  EXPECT_EQ(g_out.x(), 0.0);
  EXPECT_EQ(g_out.z(), 0.0);
  EXPECT_NEAR(g_out.y(), g_c.y(), 1e-9);
  EXPECT_TRUE(std::isfinite(d_in));
}

// Adds or removes a small block, then compares updateBox with a full rebuild.
void checkUpdate(std::uint64_t seed, bool add) {
  Rng rng(seed);
  OccupancyGrid grid = randomGrid(rng, Vec3i(20, 16, 8), 0.2, add ? 0.01 : 0.02);
  const Vec3i lo(7, 5, 2), hi(9, 7, 4);
  if (!add) {
    for (int k = lo.z(); k <= hi.z(); ++k)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int i = lo.x(); i <= hi.x(); ++i) grid.set(Vec3i(i, j, k), true);
  }
  Esdf esdf(grid);
  const Esdf before = esdf;
  Esdf no_margin = esdf;
  for (Esdf* e : {&esdf, &no_margin}) {
    for (int k = lo.z(); k <= hi.z(); ++k)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int i = lo.x(); i <= hi.x(); ++i) e->mutableGrid().set(Vec3i(i, j, k), add);
  }
  const Esdf full(esdf.grid());
  // A margin covering the farthest nearest-voxel distance inside the box makes it exact.
  double far_m = 0.0;
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i)
        far_m = std::max(far_m, std::abs(full.voxelDistance(Vec3i(i, j, k))));
  const int margin = static_cast<int>(std::ceil(far_m / 0.2)) + 1;
  esdf.updateBox(lo, hi, margin);
  no_margin.updateBox(lo, hi, 0);
  bool differs_without_margin = false;
  const Vec3i& n = grid.size();
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        const Vec3i idx(i, j, k);
        const bool in_box = (idx.array() >= lo.array()).all() && (idx.array() <= hi.array()).all();
        const bool in_grown = (idx.array() >= lo.array() - margin).all() &&
                              (idx.array() <= hi.array() + margin).all();
        if (in_box) {
          ASSERT_FLOAT_EQ(esdf.voxelDistance(idx), full.voxelDistance(idx)) << idx.transpose();
          differs_without_margin |= no_margin.voxelDistance(idx) != full.voxelDistance(idx);
        } else if (!in_grown) {
          ASSERT_EQ(esdf.voxelDistance(idx), before.voxelDistance(idx)) << idx.transpose();
        }
      }
  // The sparse map puts nearest obstacles outside the box, so the margin matters.
  EXPECT_TRUE(differs_without_margin);
}

TEST(Esdf, UpdateBoxAfterAddingObstacleEqualsRebuild) { checkUpdate(21, true); }
TEST(Esdf, UpdateBoxAfterRemovingObstacleEqualsRebuild) { checkUpdate(22, false); }

}  // namespace
}  // namespace swarmplan::map
