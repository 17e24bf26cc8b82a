#include <gtest/gtest.h>

#include "frontend_test_util.h"
#include "swarmplan/common/rng.h"
#include "swarmplan/frontend/astar.h"
#include "swarmplan/frontend/topo_prm.h"
#include "swarmplan/map/esdf.h"
#include "swarmplan/map/forest_generator.h"

namespace swarmplan::frontend {
namespace {

using testing::validPath;

// The paper's world: 40 x 30 x 2 m, 0.2 m voxels, 100 boxes + 50 cylinders, start and goal
// ~20 m apart. Topo-PRM, or the A* fallback, must find a collision-free path every time.
TEST(TopoPrm, SeededPaperForests) {
  const int num_seeds = testing::smallScale() ? 4 : 20;
  const map::Bounds bounds{Vec3(-20, -15, 0), Vec3(20, 15, 2)};
  int topo_successes = 0;
  for (int seed = 0; seed < num_seeds; ++seed) {
    Rng pick(1000 + seed);
    const Vec3 s(-10, pick.uniform(-5, 5), 1.0);
    const Vec3 g(10, pick.uniform(-5, 5), 1.0);
    map::WorldMap world{bounds, 0.2,
                        map::generateForest(bounds, map::ForestOptions{}, {s, g},
                                            static_cast<std::uint64_t>(seed))};
    const map::OccupancyGrid inflated = map::rasterize(world, testing::kDroneRadius);
    const map::Esdf esdf(map::rasterize(world, 0.0));
    const TopoResult r = TopoPrm().search(s, g, inflated, esdf, static_cast<std::uint64_t>(seed));
    if (r.ok()) {
      ++topo_successes;
      for (const Path& p : r.paths) EXPECT_TRUE(validPath(p, s, g, inflated)) << "seed " << seed;
      continue;
    }
    const AStarResult a = AStar().search(s, g, inflated);
    ASSERT_TRUE(a.ok()) << "seed " << seed << ": topo " << r.reason << "; A* " << a.reason;
    EXPECT_TRUE(validPath(a.path, s, g, inflated)) << "seed " << seed;
  }
  EXPECT_GE(topo_successes, num_seeds - 1);
}

}  // namespace
}  // namespace swarmplan::frontend
