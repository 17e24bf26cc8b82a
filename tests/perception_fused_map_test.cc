#include "swarmplan/perception/fused_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "perception_test_util.h"
#include "swarmplan/common/check.h"
#include "swarmplan/common/rng.h"
#include "swarmplan/map/esdf.h"
#include "swarmplan/map/forest_generator.h"
#include "swarmplan/perception/depth_camera.h"
#include "test_scale.h"

namespace swarmplan::perception {
namespace {

using swarmplan::testing::smallScale;
using test::bounds;
using test::box;

template <typename F>
void forEachVoxel(const map::OccupancyGrid& g, F&& f) {
  for (int k = 0; k < g.size().z(); ++k)
    for (int j = 0; j < g.size().y(); ++j)
      for (int i = 0; i < g.size().x(); ++i) f(Vec3i(i, j, k));
}

// Wall face at x = 3.05, 5 cm inside voxel column x in [3.0, 3.2) (centre 3.1).
struct WallScene {
  map::Bounds b = bounds(Vec3(-1, -6, 0), Vec3(7, 6, 2));
  double res = 0.2;
  std::vector<map::Obstacle> wall = {box(Vec3(3.05, -5.5, 0.0), Vec3(3.45, 5.5, 2.0))};
  Vec3 eye = Vec3(0.0, 0.0, 1.0);

  DepthImage frame() const {
    Rng rng(1);
    return DepthCamera().render(eye, cameraRotation(0.0), wall, b, rng);
  }
};

TEST(PerceptionFusedMap, WallFrameMarksFaceCarvesFrontLeavesRestUnknown) {
  const WallScene s;
  FusedMapOptions observed_only;
  observed_only.occluded_layer = false;  // what the frame observes (the prior: next test)
  FusedMap fm(s.b, s.res, observed_only);
  fm.integrate(s.frame());
  const auto& g = fm.occupancy();
  int face = 0, carved = 0, behind = 0, outside = 0, occupied = 0;
  forEachVoxel(g, [&](const Vec3i& idx) {
    const Vec3 c = g.toCenter(idx);
    const double x = c.x(), ay = std::abs(c.y()), az = std::abs(c.z() - 1.0);
    const VoxelState st = fm.state(idx);
    if (st == VoxelState::kOccupied) {
      ASSERT_NEAR(x, 3.1, 1e-9) << "only the wall's face layer is hit";
      ++occupied;
    }
    if (std::abs(x - 3.1) < 1e-9 && ay <= 2.75) {
      // Visible face, inside the 90 deg horizontal fov (|y| < 3 at the wall).
      ASSERT_EQ(st, VoxelState::kOccupied) << c.transpose();
      ASSERT_TRUE(g.occupied(idx));
      ++face;
    } else if (x >= 0.3 && x <= 2.95 && ay <= x - 0.3 && az <= 0.75 * x - 0.3) {
      // Strictly inside the frustum in front of the wall.
      ASSERT_EQ(st, VoxelState::kFree) << c.transpose();
      ASSERT_FALSE(g.occupied(idx));
      ++carved;
    } else if (x >= 3.2) {
      ASSERT_EQ(st, VoxelState::kUnknown) << c.transpose();  // inside and behind the wall
      ++behind;
    } else if (x < -0.2 || (x <= 2.95 && ay >= x + 0.4)) {
      ASSERT_EQ(st, VoxelState::kUnknown) << c.transpose();  // outside the fov
      ++outside;
    }
  });
  EXPECT_EQ(face, 28 * 10);  // |y| <= 2.7: 28 columns, 10 layers
  EXPECT_GT(carved, 1000);
  EXPECT_GT(behind, 5000);
  EXPECT_GT(outside, 1000);

  // ESDF and inflation from the fused face: 1 m in front of the face on the axis.
  EXPECT_NEAR(fm.esdf().voxelDistance(g.toIndex(Vec3(2.1, 0.1, 1.1))), 1.0, 1e-5);
  EXPECT_TRUE(fm.inflated().occupiedAt(Vec3(2.9, 0.1, 1.1)));   // 0.2 m from the face voxels
  EXPECT_FALSE(fm.inflated().occupiedAt(Vec3(2.7, 0.1, 1.1)));  // 0.4 m
  EXPECT_FALSE(fm.inflated().occupiedAt(Vec3(4.5, 0.1, 1.1)));  // unknown counts as free

  const FusedMapStats& st = fm.stats();
  EXPECT_EQ(st.frames, 1u);
  EXPECT_EQ(st.rays, 80u * 60u);  // default stride 2
  EXPECT_GT(st.voxel_visits, st.voxel_updates);
  EXPECT_EQ(st.voxels_changed, static_cast<std::uint64_t>(occupied));  // unknown-as-free
  EXPECT_EQ(st.esdf_updates, 1u);
  ASSERT_TRUE(fm.lastUpdateBox().has_value());
  EXPECT_EQ(fm.lastUpdateBox()->lo.x(), 20);
  EXPECT_EQ(fm.lastUpdateBox()->hi.x(), 20);
}

// A dropout (NaN: the surface gave no return) is no evidence along its ray: a frame whose wall
// pixels all dropped out leaves every voxel unknown, where the same frame with the pixels as
// misses (+inf, nothing within range) would carve the whole frustum, through the wall.
TEST(PerceptionFusedMap, DropoutsLeaveTheirRaysUnknown) {
  const WallScene s;
  DepthImage dropped = s.frame();
  DepthImage missed = dropped;
  for (float& d : dropped.depth_m) d = std::numeric_limits<float>::quiet_NaN();
  for (float& d : missed.depth_m) d = std::numeric_limits<float>::infinity();
  FusedMap a(s.b, s.res), b(s.b, s.res);
  a.integrate(dropped);
  b.integrate(missed);
  int known_a = 0, known_b = 0;
  forEachVoxel(a.occupancy(), [&](const Vec3i& idx) {
    known_a += a.known(idx) ? 1 : 0;
    known_b += b.known(idx) ? 1 : 0;
  });
  EXPECT_EQ(known_a, 0);
  EXPECT_EQ(a.stats().rays, 0u);
  EXPECT_EQ(b.state(b.occupancy().toIndex(Vec3(3.1, 0.1, 1.1))), VoxelState::kFree);
  EXPECT_GT(known_b, 1000);
}

// The occluded-layer prior: the voxel layer right behind the seen face (inside the 0.4 m wall,
// hidden from the camera) is occupied in the binary view while still unknown, the layer beyond it
// is not, and the first rays through the layer (the wall gone, seen from behind) free it. Without
// the prior the layer is free: a thin wall is one voxel thick in the map.
TEST(PerceptionFusedMap, OccludedLayerOccupiesTheHiddenLayerUntilObserved) {
  const WallScene s;
  const Vec3 hidden(3.3, 0.1, 1.1);  // voxel [3.2, 3.4): inside the wall, behind the face voxel
  const Vec3 beyond(3.5, 0.1, 1.1);  // voxel [3.4, 3.6): two voxels behind the face
  FusedMapOptions none;
  none.occluded_layer = false;
  FusedMap without(s.b, s.res, none);
  FusedMap with(s.b, s.res);
  ASSERT_TRUE(with.options().occluded_layer);  // on by default
  const DepthImage img = s.frame();
  without.integrate(img);
  with.integrate(img);
  EXPECT_FALSE(without.occupancy().occupiedAt(hidden));
  EXPECT_TRUE(with.occupancy().occupiedAt(hidden));
  EXPECT_EQ(with.stateAt(hidden), VoxelState::kUnknown);  // a prior, not an observation
  EXPECT_FALSE(with.occupancy().occupiedAt(beyond));
  EXPECT_GT(with.stats().occluded_voxels, 200u);
  EXPECT_EQ(without.stats().occluded_voxels, 0u);
  // The observed voxels are the same in both maps.
  forEachVoxel(with.occupancy(), [&](const Vec3i& idx) {
    ASSERT_EQ(with.state(idx), without.state(idx));
    if (with.state(idx) != VoxelState::kUnknown) {
      ASSERT_EQ(with.occupancy().occupied(idx), without.occupancy().occupied(idx));
    }
  });
  // Every prior voxel lies inside the wall: behind a face voxel (x centre 3.3), or in the face
  // layer itself beside a voxel a ray entered sideways (the face cuts the voxels at x = 3.05).
  forEachVoxel(with.occupancy(), [&](const Vec3i& idx) {
    if (with.state(idx) == VoxelState::kUnknown && with.occupancy().occupied(idx)) {
      const double x = with.occupancy().toCenter(idx).x();
      ASSERT_TRUE(std::abs(x - 3.3) < 1e-9 || std::abs(x - 3.1) < 1e-9) << x;
    }
  });
  // The field and the inflated grid follow the prior, and the local update agrees with a full
  // rebuild.
  const Vec3 front(2.6, 0.1, 1.1);
  const map::Esdf full(with.occupancy());
  EXPECT_NEAR(with.esdf().distance(front), full.distance(front), 1e-5);
  EXPECT_TRUE(with.inflated().occupiedAt(Vec3(3.5, 0.1, 1.1)));  // 0.2 m from the prior layer
  EXPECT_FALSE(without.inflated().occupiedAt(Vec3(3.5, 0.1, 1.1)));
  // Seen from behind with the wall gone, the rays pass through the layer: observed free.
  Rng rng(2);
  const DepthImage from_behind =
      DepthCamera().render(Vec3(6.0, 0.0, 1.0), cameraRotation(std::numbers::pi), {}, s.b, rng);
  with.integrate(from_behind);
  EXPECT_EQ(with.stateAt(hidden), VoxelState::kFree);
  EXPECT_FALSE(with.occupancy().occupiedAt(hidden));
  const map::Esdf rebuilt(with.occupancy());
  EXPECT_NEAR(with.esdf().distance(hidden), rebuilt.distance(hidden), 1e-5);
}

// The occluded layer's column: a wall seen from 1 m shows only the band of its face within the
// camera's vertical field of view (+-37 deg: z 0.25-1.75 m). The never-observed voxels of the
// face's column above and below that band are occupied (a wall has height), the space in front
// of them is not, and a frame that observes them (the wall gone, seen from farther away) frees
// them. Without the prior the wall's top is free: the front end and the optimizer plan over it.
TEST(PerceptionFusedMap, OccludedLayerContinuesASeenFaceAboveAndBelowTheFieldOfView) {
  const map::Bounds b = bounds(Vec3(-4, -3, 0), Vec3(4, 3, 4));
  const double res = 0.1;
  const std::vector<map::Obstacle> wall = {box(Vec3(1.0, -2.0, 0.0), Vec3(1.4, 2.0, 4.0))};
  const Vec3 eye(0.0, 0.0, 1.0);
  Rng rng(1);
  const DepthImage img = DepthCamera().render(eye, cameraRotation(0.0), wall, b, rng);
  FusedMapOptions none;
  none.occluded_layer = false;
  FusedMap without(b, res, none);
  FusedMap with(b, res);
  without.integrate(img);
  with.integrate(img);
  const Vec3 seen(1.05, 0.05, 1.05), top(1.05, 0.05, 3.05), low(1.05, 0.05, 0.05);
  ASSERT_EQ(with.stateAt(seen), VoxelState::kOccupied);
  ASSERT_EQ(with.stateAt(top), VoxelState::kUnknown);  // above the field of view
  EXPECT_TRUE(with.occupancy().occupiedAt(top));
  EXPECT_TRUE(with.occupancy().occupiedAt(low));
  EXPECT_FALSE(without.occupancy().occupiedAt(top));
  EXPECT_FALSE(with.occupancy().occupiedAt(Vec3(0.85, 0.05, 3.05)));  // in front of the column
  EXPECT_LT(with.esdf().distance(Vec3(0.6, 0.05, 3.05)), 0.5);
  EXPECT_GT(without.esdf().distance(Vec3(0.6, 0.05, 3.05)), 0.5);
  // Observed from 3.5 m with the wall gone: rays through the column free it.
  const DepthImage far = DepthCamera().render(Vec3(-2.5, 0.0, 2.0), cameraRotation(0.0), {}, b, rng);
  with.integrate(far);
  EXPECT_EQ(with.stateAt(top), VoxelState::kFree);
  EXPECT_FALSE(with.occupancy().occupiedAt(top));
}

// A ray grazing a wall along its face and hitting it near its end puts the prior inside the wall
// (across the face the ray entered through), not past the end along the ray.
TEST(PerceptionFusedMap, OccludedLayerFollowsTheSurfaceNotTheRay) {
  // Wall x in [1.0, 1.4], y in [-3, 1.0]; the camera at (0.5, -2.5) looks along +y, beside it.
  const map::Bounds b = bounds(Vec3(-1, -4, 0), Vec3(4, 4, 2));
  const std::vector<map::Obstacle> wall = {box(Vec3(1.0, -3.0, 0.0), Vec3(1.4, 1.0, 2.0))};
  FusedMap m(b, 0.2);
  Rng rng(3);
  m.integrate(DepthCamera().render(Vec3(0.5, -2.5, 1.0), cameraRotation(0.5 * std::numbers::pi),
                                   wall, b, rng));
  int prior = 0;
  forEachVoxel(m.occupancy(), [&](const Vec3i& idx) {
    if (m.state(idx) == VoxelState::kUnknown && m.occupancy().occupied(idx)) {
      ++prior;
      const Vec3 c = m.occupancy().toCenter(idx);
      ASSERT_TRUE(c.x() > 1.0 && c.x() < 1.4 && c.y() < 1.0) << c.transpose();  // inside
    }
  });
  EXPECT_GT(prior, 10);
}

TEST(PerceptionFusedMap, UnknownPolicy) {
  const WallScene s;
  FusedMapOptions cautious;
  cautious.unknown_policy = UnknownPolicy::kOccupied;
  FusedMap occ(s.b, s.res, cautious);
  FusedMap free(s.b, s.res);
  const Vec3 unseen(5.0, 0.1, 1.1);  // behind the wall
  const Vec3 carved(1.5, 0.1, 1.1);  // in view, in front of the wall
  EXPECT_TRUE(occ.occupancy().occupiedAt(unseen));
  EXPECT_TRUE(occ.occupancy().occupiedAt(carved));
  EXPECT_TRUE(occ.inflated().occupiedAt(carved));
  EXPECT_LT(occ.esdf().distance(carved), 0.0);
  EXPECT_FALSE(free.occupancy().occupiedAt(unseen));
  EXPECT_EQ(occ.stateAt(unseen), VoxelState::kUnknown);
  EXPECT_EQ(free.stateAt(unseen), VoxelState::kUnknown);

  const DepthImage img = s.frame();
  occ.integrate(img);
  free.integrate(img);
  EXPECT_TRUE(occ.occupancy().occupiedAt(unseen));
  EXPECT_FALSE(free.occupancy().occupiedAt(unseen));
  EXPECT_FALSE(occ.occupancy().occupiedAt(carved));
  EXPECT_FALSE(occ.inflated().occupiedAt(carved));
  EXPECT_EQ(occ.stateAt(carved), VoxelState::kFree);
  // The carved frustum is surrounded by unknown (occupied) space: 1.5 m ahead on the axis the
  // nearest is the wall face 1.6 m away, or the frustum's side, whichever the field says is
  // nearer; it must agree with a full rebuild there.
  const map::Esdf full(occ.occupancy());
  EXPECT_NEAR(occ.esdf().distance(carved), full.distance(carved), 1e-5);
  EXPECT_GT(occ.esdf().distance(carved), 0.5);
  // Identical occupied faces.
  forEachVoxel(occ.occupancy(), [&](const Vec3i& idx) {
    if (occ.state(idx) == VoxelState::kOccupied) ASSERT_EQ(free.state(idx), VoxelState::kOccupied);
  });
}

TEST(PerceptionFusedMap, MarkFreeClearsASphereWithoutTouchingTheRest) {
  const WallScene s;
  FusedMapOptions cautious;
  cautious.unknown_policy = UnknownPolicy::kOccupied;
  FusedMap m(s.b, s.res, cautious);
  m.markFree(s.eye, 0.5);
  m.updateDistanceField();
  int freed = 0;
  forEachVoxel(m.occupancy(), [&](const Vec3i& idx) {
    const double d = (m.occupancy().toCenter(idx) - s.eye).norm();
    if (d <= 0.5) {
      ++freed;
      EXPECT_EQ(m.state(idx), VoxelState::kFree);
      EXPECT_FALSE(m.occupancy().occupied(idx));
    } else {
      EXPECT_EQ(m.state(idx), VoxelState::kUnknown);
      EXPECT_TRUE(m.occupancy().occupied(idx));
    }
  });
  EXPECT_GT(freed, 40);  // about (4/3) pi 0.5^3 / 0.2^3 = 65 voxel centres
  // The field agrees with a full rebuild: at the centre the nearest unknown voxel is > 0.3 m away.
  const map::Esdf full(m.occupancy());
  EXPECT_NEAR(m.esdf().distance(s.eye), full.distance(s.eye), 1e-5);
  EXPECT_GT(m.esdf().distance(s.eye), 0.3);
  // A frame still marks the wall it sees; the freed sphere stays free.
  m.integrate(s.frame());
  EXPECT_EQ(m.stateAt(Vec3(3.1, 0.1, 1.1)), VoxelState::kOccupied);
  EXPECT_EQ(m.stateAt(s.eye + Vec3(0, 0, -0.3)), VoxelState::kFree);  // below the camera's fov
}

TEST(PerceptionFusedMap, HitsWinAndMissesClearOverFrames) {
  const WallScene s;
  FusedMapOptions opt;
  opt.pixel_stride = 1;  // a ray passes within occupied_clear_radius_m of the face voxel centre
  opt.occupied_clear_radius_m = 0.02;  // misses clear (the default 0: never)
  FusedMap fm(s.b, s.res, opt);
  const DepthImage with_wall = s.frame();
  Rng rng(1);
  const DepthImage empty = DepthCamera().render(s.eye, cameraRotation(0.0), {}, s.b, rng);
  const Vec3i face = fm.occupancy().toIndex(Vec3(3.1, 0.1, 1.1));
  fm.integrate(with_wall);
  EXPECT_NEAR(fm.logOdds(face), 0.85, 1e-6);
  fm.integrate(with_wall);
  EXPECT_NEAR(fm.logOdds(face), 1.7, 1e-6);
  // The wall is gone: misses bring it back below the threshold after three frames.
  fm.integrate(empty);
  fm.integrate(empty);
  EXPECT_EQ(fm.state(face), VoxelState::kOccupied);
  fm.integrate(empty);
  EXPECT_EQ(fm.state(face), VoxelState::kFree);
  EXPECT_FALSE(fm.occupancy().occupied(face));
  for (int i = 0; i < 10; ++i) fm.integrate(empty);
  EXPECT_NEAR(fm.logOdds(face), -2.0, 1e-6);  // clamped
}

TEST(PerceptionFusedMap, StrideAndBatchedDistanceUpdate) {
  const WallScene s;
  FusedMapOptions opt;
  opt.pixel_stride = 4;
  FusedMap fm(s.b, s.res, opt);
  const DepthImage img = s.frame();
  fm.fuseFrame(img);
  EXPECT_EQ(fm.stats().rays, 40u * 30u);
  // Binary view updated, distance field not yet.
  const Vec3 face(3.1, 0.1, 1.1);
  EXPECT_TRUE(fm.occupancy().occupiedAt(face));
  EXPECT_GT(fm.esdf().distance(face), 0.0);
  EXPECT_FALSE(fm.inflated().occupiedAt(face));
  fm.updateDistanceField();
  EXPECT_LT(fm.esdf().distance(face), 0.0);
  EXPECT_TRUE(fm.inflated().occupiedAt(face));
  EXPECT_EQ(fm.stats().esdf_updates, 1u);
  fm.updateDistanceField();  // nothing pending
  EXPECT_EQ(fm.stats().esdf_updates, 1u);
}

void forestFlight(const FusedMapOptions& options) {
  const map::Bounds b = bounds(Vec3(-6, -4, 0), Vec3(6, 4, 2));
  const double res = 0.2;
  std::vector<Vec3> path_clear;
  for (double x = -5.0; x <= 5.0; x += 1.0) path_clear.emplace_back(x, 0.0, 1.0);
  map::ForestOptions fo;
  fo.num_boxes = 14;
  fo.num_cylinders = 8;
  fo.clear_radius_m = 1.0;
  const std::vector<map::Obstacle> obstacles = map::generateForest(b, fo, path_clear, 11);
  map::WorldMap world;
  world.bounds = b;
  world.resolution_m = res;
  world.obstacles = obstacles;
  const map::OccupancyGrid truth = map::rasterize(world, 0.0);

  FusedMap fm(b, res, options);
  const DepthCamera cam;
  Rng rng(3);
  const int frames = smallScale() ? 8 : 20;
  // Ground-truth obstacle voxels in view within range: those a pixel ray enters where it meets
  // the surface. Only centres deeper than occupied_clear_radius_m inside are guaranteed (closer
  // to the surface a grazing ray may legitimately pass next to the centre in free space).
  std::vector<std::uint8_t> seen(truth.voxelCount(), 0);
  const double margin = fm.esdfMarginVoxels() * res;
  int esdf_compared = 0;
  for (int f = 0; f < frames; ++f) {
    const double s = static_cast<double>(f) / (frames - 1);
    const Vec3 eye(-5.0 + 9.0 * s, 0.2 * std::sin(6.0 * s), 1.0);
    const double yaw = 0.6 * std::sin(9.0 * s);
    const DepthImage img = cam.render(eye, cameraRotation(yaw), obstacles, b, rng);
    const int stride = fm.options().pixel_stride;
    for (int v = 0; v < img.height_px; v += stride) {
      for (int u = 0; u < img.width_px; u += stride) {
        const double d = img.depth(u, v);
        if (!std::isfinite(d)) continue;
        const Vec3 dir = img.rayWorld(u, v);
        const Vec3 p = eye + (d + 1e-6) * dir;
        if (!b.contains(p)) continue;
        const Vec3i idx = truth.toIndex(p);
        if (truth.occupied(idx)) seen[truth.linear(idx)] = 1;
      }
    }
    fm.integrate(img);

    // Local ESDF vs a full rebuild of the fused grid inside this frame's update box: values up
    // to the margin are exact, larger ones may only be overestimated.
    if (!fm.lastUpdateBox().has_value() || fm.stats().esdf_updates != static_cast<unsigned>(f + 1))
      continue;
    const VoxelBox ub = *fm.lastUpdateBox();
    const map::Esdf full(fm.occupancy());
    for (int k = ub.lo.z(); k <= ub.hi.z(); ++k)
      for (int j = ub.lo.y(); j <= ub.hi.y(); ++j)
        for (int i = ub.lo.x(); i <= ub.hi.x(); ++i) {
          const Vec3i idx(i, j, k);
          const double local = fm.esdf().voxelDistance(idx);
          const double ref = full.voxelDistance(idx);
          if (std::abs(ref) <= margin) {
            ASSERT_NEAR(local, ref, 1e-5) << "frame " << f << " voxel " << idx.transpose();
            ++esdf_compared;
          } else {
            ASSERT_GE(std::abs(local), std::abs(ref) - 1e-5) << idx.transpose();
            ASSERT_EQ(local > 0, ref > 0);
          }
        }
    // The inflated grid is exact everywhere.
    forEachVoxel(truth, [&](const Vec3i& idx) {
      ASSERT_EQ(fm.inflated().occupied(idx), full.voxelDistance(idx) <= 0.2 + 1e-5)
          << "frame " << f << " voxel " << idx.transpose();
    });
  }
  EXPECT_GT(esdf_compared, 1000);

  const double clear_r = fm.options().occupied_clear_radius_m;
  int seen_count = 0, missed = 0, shallow = 0, shallow_missed = 0, fused_occupied = 0;
  forEachVoxel(truth, [&](const Vec3i& idx) {
    const Vec3 c = truth.toCenter(idx);
    const bool occupied = fm.state(idx) == VoxelState::kOccupied;
    if (seen[truth.linear(idx)] != 0) {
      if (map::signedDistance(obstacles, c) > -clear_r) {
        ++shallow;
        if (!occupied) ++shallow_missed;
      } else {
        ++seen_count;
        if (!occupied) ++missed;
      }
    }
    // No phantom obstacles: an occupied voxel holds a piece of obstacle surface.
    if (occupied) {
      ++fused_occupied;
      ASSERT_LE(map::signedDistance(obstacles, c), 0.5 * std::sqrt(3.0) * res + 1e-9)
          << c.transpose();
    }
  });
  EXPECT_GT(seen_count, 150);
  EXPECT_EQ(missed, 0) << "of " << seen_count << " seen ground-truth obstacle voxels";
  // Shallow ones mostly survive too.
  EXPECT_LE(shallow_missed, shallow / 10) << "of " << shallow;
  EXPECT_GE(fused_occupied, seen_count);
  EXPECT_EQ(fm.stats().frames, static_cast<unsigned>(frames));
}

TEST(PerceptionFusedMap, ForestFlightMatchesGroundTruthAndFullRebuild) { forestFlight({}); }

TEST(PerceptionFusedMap, ForestFlightEveryPixelUnknownOccupied) {
  FusedMapOptions o;
  o.pixel_stride = 1;
  o.unknown_policy = UnknownPolicy::kOccupied;
  forestFlight(o);
}

TEST(PerceptionFusedMap, RejectsMisuse) {
  const map::Bounds b = bounds(Vec3(0, 0, 0), Vec3(2, 2, 2));
  FusedMapOptions o;
  o.hit_log_odds = -1.0;
  EXPECT_THROW(FusedMap(b, 0.2, o), UsageError);
  o = {};
  o.occupied_threshold_log_odds = 5.0;
  EXPECT_THROW(FusedMap(b, 0.2, o), UsageError);
  o = {};
  o.pixel_stride = 0;
  EXPECT_THROW(FusedMap(b, 0.2, o), UsageError);
  FusedMap fm(b, 0.2);
  DepthImage bad;
  EXPECT_THROW(fm.fuseFrame(bad), UsageError);
  EXPECT_THROW((void)fm.logOdds(Vec3i(-1, 0, 0)), UsageError);
  EXPECT_EQ(fm.stateAt(Vec3(-1, 0, 0)), VoxelState::kOccupied);
}

}  // namespace
}  // namespace swarmplan::perception
