// Micro-benchmarks of the world-model hot paths on the paper-size forest.
#include <benchmark/benchmark.h>

#include <vector>

#include "swarmplan/common/rng.h"
#include "swarmplan/map/esdf.h"
#include "swarmplan/map/forest_generator.h"
#include "swarmplan/map/occupancy_grid.h"
#include "swarmplan/map/raycast.h"

namespace swarmplan::map {
namespace {

// 40 x 30 x 2 m at 0.2 m (200 x 150 x 10 voxels), 100 boxes + 50 cylinders, seed 1.
WorldMap paperWorld() {
  WorldMap w;
  w.bounds.min = Vec3(-20.0, -15.0, 0.0);
  w.bounds.max = Vec3(20.0, 15.0, 2.0);
  w.resolution_m = 0.2;
  w.obstacles = generateForest(w.bounds, ForestOptions(), {}, 1);
  return w;
}

std::vector<Vec3> randomPoints(const Bounds& b, int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3> out(n);
  for (auto& p : out) {
    p = Vec3(rng.uniform(b.min.x(), b.max.x()), rng.uniform(b.min.y(), b.max.y()),
             rng.uniform(b.min.z(), b.max.z()));
  }
  return out;
}

void BM_EsdfBuildPaperMap(benchmark::State& state) {
  Esdf esdf(rasterize(paperWorld(), 0.0));
  for (auto _ : state) {
    esdf.rebuild();
    benchmark::ClobberMemory();
  }
  state.counters["voxels"] = static_cast<double>(esdf.grid().voxelCount());
}
BENCHMARK(BM_EsdfBuildPaperMap)->Unit(benchmark::kMillisecond);

void BM_EsdfQueryDistanceGradient(benchmark::State& state) {
  const WorldMap world = paperWorld();
  const Esdf esdf(rasterize(world, 0.0));
  const std::vector<Vec3> points = randomPoints(world.bounds, 4096, 2);
  std::size_t n = 0;
  Vec3 grad;
  for (auto _ : state) {
    benchmark::DoNotOptimize(esdf.distanceAndGradient(points[n], &grad));
    benchmark::DoNotOptimize(grad);
    n = (n + 1) & 4095;
  }
}
BENCHMARK(BM_EsdfQueryDistanceGradient);

void BM_Rasterize(benchmark::State& state) {
  const WorldMap world = paperWorld();
  for (auto _ : state) {
    OccupancyGrid grid = rasterize(world, 0.3);
    benchmark::DoNotOptimize(grid.data().data());
  }
}
BENCHMARK(BM_Rasterize)->Unit(benchmark::kMillisecond);

void BM_LineOfSight(benchmark::State& state) {
  const WorldMap world = paperWorld();
  const OccupancyGrid grid = rasterize(world, 0.3);
  // Segments of up to ~5 m, typical of front-end visibility checks.
  Rng rng(3);
  std::vector<std::pair<Vec3, Vec3>> segments(4096);
  for (auto& s : segments) {
    s.first = randomPoints(world.bounds, 1, rng.next())[0];
    s.second = s.first + Vec3(rng.uniform(-3.5, 3.5), rng.uniform(-3.5, 3.5), rng.uniform(-1, 1));
  }
  std::size_t n = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(lineOfSight(grid, segments[n].first, segments[n].second));
    n = (n + 1) & 4095;
  }
}
BENCHMARK(BM_LineOfSight);

}  // namespace
}  // namespace swarmplan::map
