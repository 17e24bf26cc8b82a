#include "swarmplan/map/obstacles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace swarmplan::map {
namespace {

Box unitBox() {
  Box b;
  b.min = Vec3(0.0, 0.0, 0.0);
  b.max = Vec3(2.0, 4.0, 6.0);
  return b;
}

Cylinder testCylinder() {
  Cylinder c;
  c.center = Vec2(1.0, -1.0);
  c.radius_m = 0.5;
  c.z_min_m = 0.0;
  c.z_max_m = 3.0;
  return c;
}

TEST(Obstacles, BoxSignedDistance) {
  const Obstacle box = unitBox();
  EXPECT_DOUBLE_EQ(signedDistance(box, Vec3(1.0, 2.0, 3.0)), -1.0);  // centre: nearest x face
  EXPECT_DOUBLE_EQ(signedDistance(box, Vec3(1.5, 2.0, 3.0)), -0.5);
  EXPECT_DOUBLE_EQ(signedDistance(box, Vec3(3.0, 2.0, 3.0)), 1.0);             // beside a face
  EXPECT_DOUBLE_EQ(signedDistance(box, Vec3(3.0, 5.0, 3.0)), std::sqrt(2.0));  // edge
  EXPECT_DOUBLE_EQ(signedDistance(box, Vec3(-1.0, -2.0, 8.0)), 3.0);           // corner (1,2,2)
  EXPECT_DOUBLE_EQ(signedDistance(box, Vec3(2.0, 1.0, 1.0)), 0.0);             // on the surface
}

TEST(Obstacles, CylinderSignedDistance) {
  const Obstacle cyl = testCylinder();
  EXPECT_DOUBLE_EQ(signedDistance(cyl, Vec3(1.0, -1.0, 1.5)), -0.5);  // axis: radial wins
  EXPECT_DOUBLE_EQ(signedDistance(cyl, Vec3(1.0, -1.0, 0.2)), -0.2);  // near the bottom cap
  EXPECT_DOUBLE_EQ(signedDistance(cyl, Vec3(3.0, -1.0, 1.0)), 1.5);   // radial outside
  EXPECT_DOUBLE_EQ(signedDistance(cyl, Vec3(1.2, -1.0, 4.0)), 1.0);   // above the cap
  EXPECT_DOUBLE_EQ(signedDistance(cyl, Vec3(1.0, -1.0, -2.0)), 2.0);  // below the cap
  // Above and beside: distance to the rim circle, sqrt(radial^2 + vertical^2).
  EXPECT_NEAR(signedDistance(cyl, Vec3(1.0, 2.0, 7.0)), std::hypot(2.5, 4.0), 1e-12);
  EXPECT_NEAR(signedDistance(cyl, Vec3(1.0 + 0.5, -1.0, 3.0)), 0.0, 1e-15);  // on the rim
}

TEST(Obstacles, CylinderMatchesBruteForceSurfaceSampling) {
  // Distance from outside points to a dense sampling of the cylinder surface.
  const Cylinder c = testCylinder();
  const Obstacle cyl = c;
  const Vec3 points[] = {Vec3(2.0, 0.5, 4.0), Vec3(-1.0, -1.0, -0.5), Vec3(1.1, -0.9, 3.7),
                         Vec3(3.0, 1.0, 1.0)};
  for (const Vec3& p : points) {
    double best = std::numeric_limits<double>::infinity();
    const int n = 400;
    for (int a = 0; a < n; ++a) {
      const double th = 2.0 * M_PI * a / n;
      const Vec2 dir(std::cos(th), std::sin(th));
      for (int s = 0; s <= n; ++s) {
        const double f = static_cast<double>(s) / n;
        // Side wall, then the two caps.
        const Vec2 rim = c.center + c.radius_m * dir;
        best = std::min(best, (p - Vec3(rim.x(), rim.y(), c.z_max_m * f)).norm());
        const Vec2 cap = c.center + c.radius_m * f * dir;
        best = std::min(best, (p - Vec3(cap.x(), cap.y(), c.z_min_m)).norm());
        best = std::min(best, (p - Vec3(cap.x(), cap.y(), c.z_max_m)).norm());
      }
    }
    EXPECT_NEAR(signedDistance(cyl, p), best, 2e-2) << p.transpose();
  }
}

TEST(Obstacles, MinimumOverObstaclesAndBoundingBox) {
  const std::vector<Obstacle> obstacles{unitBox(), testCylinder()};
  const Vec3 p(1.0, -2.0, 1.0);  // 0.5 from the cylinder, 2 from the box
  EXPECT_DOUBLE_EQ(signedDistance(obstacles, p), 0.5);
  EXPECT_EQ(signedDistance(std::vector<Obstacle>{}, p), std::numeric_limits<double>::infinity());
  const Box bb = boundingBox(testCylinder());
  EXPECT_EQ(bb.min, Vec3(0.5, -1.5, 0.0));
  EXPECT_EQ(bb.max, Vec3(1.5, -0.5, 3.0));
}

}  // namespace
}  // namespace swarmplan::map
