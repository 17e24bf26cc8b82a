#include "swarmplan/map/occupancy_grid.h"

#include <gtest/gtest.h>

#include "swarmplan/common/check.h"

namespace swarmplan::map {
namespace {

Bounds makeBounds(const Vec3& lo, const Vec3& hi) {
  Bounds b;
  b.min = lo;
  b.max = hi;
  return b;
}

// Every voxel against the definition, so the bounding-box shortcut cannot drop or add voxels.
void expectMatchesDefinition(const OccupancyGrid& grid, const std::vector<Obstacle>& obstacles,
                             double inflation_m, int* occupied_count) {
  *occupied_count = 0;
  for (int k = 0; k < grid.size().z(); ++k) {
    for (int j = 0; j < grid.size().y(); ++j) {
      for (int i = 0; i < grid.size().x(); ++i) {
        const Vec3i idx(i, j, k);
        const bool expected = signedDistance(obstacles, grid.toCenter(idx)) <= inflation_m;
        ASSERT_EQ(grid.occupied(idx), expected) << idx.transpose();
        *occupied_count += expected ? 1 : 0;
      }
    }
  }
}

TEST(OccupancyGrid, SizeIsCeilOfExtent) {
  OccupancyGrid paper(makeBounds(Vec3(-20, -15, 0), Vec3(20, 15, 2)), 0.2);
  EXPECT_EQ(paper.size(), Vec3i(200, 150, 10));
  EXPECT_EQ(paper.voxelCount(), 300000u);
  OccupancyGrid odd(makeBounds(Vec3(0, 0, 0), Vec3(1.05, 0.3, 0.1)), 0.25);
  EXPECT_EQ(odd.size(), Vec3i(5, 2, 1));
  EXPECT_THROW(OccupancyGrid(makeBounds(Vec3(0, 0, 0), Vec3(1, 1, 1)), 0.0), UsageError);
  EXPECT_THROW(OccupancyGrid(makeBounds(Vec3(0, 0, 0), Vec3(1, 0, 1)), 0.1), UsageError);
}

TEST(OccupancyGrid, IndexAndCentre) {
  OccupancyGrid grid(makeBounds(Vec3(-1, -2, 0), Vec3(1, 2, 1)), 0.5);
  EXPECT_EQ(grid.toIndex(Vec3(-1, -2, 0)), Vec3i(0, 0, 0));
  EXPECT_EQ(grid.toIndex(Vec3(-0.99, 1.9, 0.6)), Vec3i(0, 7, 1));
  EXPECT_EQ(grid.toIndex(Vec3(1, 2, 1)), Vec3i(3, 7, 1));  // max face: last voxel
  EXPECT_EQ(grid.toIndex(Vec3(-1.2, 0, 0)), Vec3i(-1, 4, 0));
  EXPECT_TRUE(grid.toCenter(Vec3i(1, 2, 0)).isApprox(Vec3(-0.25, -0.75, 0.25)));
  EXPECT_FALSE(grid.inside(grid.toIndex(Vec3(std::nan(""), 0, 0))));
}

TEST(OccupancyGrid, OutsideIsOccupied) {
  OccupancyGrid grid(makeBounds(Vec3(0, 0, 0), Vec3(1, 1, 1)), 0.25);
  EXPECT_FALSE(grid.occupied(Vec3i(0, 0, 0)));
  EXPECT_FALSE(grid.occupiedAt(Vec3(0.5, 0.5, 0.5)));
  EXPECT_FALSE(grid.occupiedAt(Vec3(1.0, 1.0, 1.0)));
  EXPECT_TRUE(grid.occupied(Vec3i(-1, 0, 0)));
  EXPECT_TRUE(grid.occupied(Vec3i(0, 4, 0)));
  EXPECT_TRUE(grid.occupiedAt(Vec3(0.5, 0.5, 1.01)));
  EXPECT_TRUE(grid.occupiedAt(Vec3(-0.01, 0.5, 0.5)));
  // The last voxel overhangs a non-multiple extent; its overhang is outside the bounds.
  OccupancyGrid odd(makeBounds(Vec3(0, 0, 0), Vec3(1.1, 1, 1)), 0.25);
  EXPECT_FALSE(odd.occupiedAt(Vec3(1.05, 0.5, 0.5)));
  EXPECT_TRUE(odd.occupiedAt(Vec3(1.15, 0.5, 0.5)));
  EXPECT_THROW(grid.set(Vec3i(4, 0, 0), true), UsageError);
}

TEST(OccupancyGrid, RasterizeBoxWithoutAndWithInflation) {
  Box box;
  box.min = Vec3(0.0, 0.0, 0.0);
  box.max = Vec3(1.0, 1.0, 1.0);
  const std::vector<Obstacle> obstacles{box};
  OccupancyGrid grid(makeBounds(Vec3(-1, -1, -1), Vec3(2, 2, 2)), 0.25);
  grid.addObstacles(obstacles, 0.0);
  int count = 0;
  expectMatchesDefinition(grid, obstacles, 0.0, &count);
  EXPECT_EQ(count, 64);  // centres 0.125 .. 0.875 on each axis
  grid.clear();
  grid.addObstacles(obstacles, 0.2);
  expectMatchesDefinition(grid, obstacles, 0.2, &count);
  // The 6^3 block around the box minus its 8 corners (corner centres are 0.2165 m away).
  EXPECT_EQ(count, 6 * 6 * 6 - 8);
  EXPECT_TRUE(grid.occupiedAt(Vec3(1.2, 0.5, 0.5)));   // centre 1.125: within 0.2
  EXPECT_FALSE(grid.occupiedAt(Vec3(1.3, 1.3, 1.3)));  // corner voxel centre 0.375*sqrt3 away
}

TEST(OccupancyGrid, RasterizeCylinderWithInflation) {
  Cylinder cyl;
  cyl.center = Vec2(0.3, -0.2);
  cyl.radius_m = 0.6;
  cyl.z_min_m = 0.0;
  cyl.z_max_m = 1.0;
  Box box;
  box.min = Vec3(1.4, 1.0, -5.0);  // partly outside the bounds: must be clipped, not crash
  box.max = Vec3(5.0, 1.7, 0.4);
  const std::vector<Obstacle> obstacles{cyl, box};
  WorldMap world;
  world.bounds = makeBounds(Vec3(-1.5, -1.5, 0.0), Vec3(2.0, 2.0, 1.6));
  world.resolution_m = 0.1;
  world.obstacles = obstacles;
  const OccupancyGrid grid = rasterize(world, 0.25);
  int count = 0;
  expectMatchesDefinition(grid, obstacles, 0.25, &count);
  EXPECT_GT(count, 0);
  // Query at voxel centres (x, -0.15): radial distances 0.75 and 0.95 against 0.6 + 0.25.
  EXPECT_TRUE(grid.occupiedAt(Vec3(1.05, -0.15, 0.55)));
  EXPECT_FALSE(grid.occupiedAt(Vec3(1.25, -0.15, 0.55)));
  EXPECT_TRUE(grid.occupiedAt(Vec3(0.35, -0.15, 1.15)));  // cap at 1.0 inflated to 1.25
  EXPECT_FALSE(grid.occupiedAt(Vec3(0.35, -0.15, 1.35)));
}

}  // namespace
}  // namespace swarmplan::map
