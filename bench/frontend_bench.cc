// Front-end hot paths on the paper's world: 40 x 30 x 2 m, 0.2 m voxels, 100 boxes + 50
// cylinders (seeded forest), start and goal ~20 m apart.
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <vector>

#include "swarmplan/common/rng.h"
#include "swarmplan/common/stats.h"
#include "swarmplan/frontend/astar.h"
#include "swarmplan/frontend/topo_prm.h"
#include "swarmplan/map/esdf.h"
#include "swarmplan/map/forest_generator.h"
#include "swarmplan/map/occupancy_grid.h"

namespace {

using swarmplan::Vec3;
namespace map = swarmplan::map;
namespace frontend = swarmplan::frontend;

struct PaperScene {
  Vec3 start{-10, -1, 1};
  Vec3 goal{10, 1, 1};
  std::unique_ptr<map::OccupancyGrid> inflated;
  std::unique_ptr<map::Esdf> esdf;

  explicit PaperScene(std::uint64_t seed) {
    const map::Bounds bounds{Vec3(-20, -15, 0), Vec3(20, 15, 2)};
    map::WorldMap world{bounds, 0.2,
                        map::generateForest(bounds, map::ForestOptions{}, {start, goal}, seed)};
    inflated = std::make_unique<map::OccupancyGrid>(map::rasterize(world, 0.2));
    esdf = std::make_unique<map::Esdf>(map::rasterize(world, 0.0));
  }
};

const PaperScene& scene(int i) {
  static const PaperScene scenes[] = {PaperScene(1), PaperScene(2), PaperScene(3), PaperScene(4)};
  return scenes[i % 4];
}

double elapsedMs(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// Per-call median and p90 (the benchmark's own figure is the mean).
void reportQuantiles(benchmark::State& state, const std::vector<double>& times_ms) {
  state.counters["median_ms"] = swarmplan::quantile(times_ms, 0.5);
  state.counters["p90_ms"] = swarmplan::quantile(times_ms, 0.9);
}

void BM_TopoPrmPaperForest(benchmark::State& state) {
  const frontend::TopoPrm prm;
  std::uint64_t seed = 0;
  int paths = 0, runs = 0, samples = 0, guards = 0;
  std::vector<double> times_ms;
  for (auto _ : state) {
    const PaperScene& sc = scene(static_cast<int>(seed % 4));
    const auto t0 = std::chrono::steady_clock::now();
    const frontend::TopoResult r = prm.search(sc.start, sc.goal, *sc.inflated, *sc.esdf, seed++);
    times_ms.push_back(elapsedMs(t0));
    benchmark::DoNotOptimize(r.paths.data());
    paths += static_cast<int>(r.paths.size());
    samples += r.stats.samples_drawn;
    guards += r.stats.guards;
    ++runs;
  }
  state.counters["paths"] = static_cast<double>(paths) / runs;
  state.counters["samples"] = static_cast<double>(samples) / runs;
  state.counters["guards"] = static_cast<double>(guards) / runs;
  reportQuantiles(state, times_ms);
}
BENCHMARK(BM_TopoPrmPaperForest)->Unit(benchmark::kMillisecond);

void BM_AstarPaperForest(benchmark::State& state) {
  const frontend::AStar astar;
  int i = 0;
  int expansions = 0, runs = 0;
  std::vector<double> times_ms;
  for (auto _ : state) {
    const PaperScene& sc = scene(i++);
    const auto t0 = std::chrono::steady_clock::now();
    const frontend::AStarResult r = astar.search(sc.start, sc.goal, *sc.inflated);
    times_ms.push_back(elapsedMs(t0));
    benchmark::DoNotOptimize(r.path.data());
    expansions += r.expansions;
    ++runs;
  }
  state.counters["expansions"] = static_cast<double>(expansions) / runs;
  reportQuantiles(state, times_ms);
}
BENCHMARK(BM_AstarPaperForest)->Unit(benchmark::kMillisecond);

}  // namespace
