// Per-frame perception cost on the paper map: render one 160x120 depth frame, fuse it into a
// drone's map, update the ESDF locally; separately and in total. Fusion runs with the default
// pixel stride 2 and with every pixel (stride:1).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "swarmplan/common/rng.h"
#include "swarmplan/map/forest_generator.h"
#include "swarmplan/perception/depth_camera.h"
#include "swarmplan/perception/fused_map.h"

namespace swarmplan::perception {
namespace {

// 40 x 30 x 2 m at 0.2 m, 100 boxes + 50 cylinders, seed 1.
const map::WorldMap& paperWorld() {
  static const map::WorldMap w = [] {
    map::WorldMap m;
    m.bounds.min = Vec3(-20.0, -15.0, 0.0);
    m.bounds.max = Vec3(20.0, 15.0, 2.0);
    m.resolution_m = 0.2;
    m.obstacles = map::generateForest(m.bounds, map::ForestOptions(), {}, 1);
    return m;
  }();
  return w;
}

struct Pose {
  Vec3 position;
  double yaw_rad;
};

// Camera poses at 1 m height with at least 0.5 m clearance, spread over the map.
std::vector<Pose> poses() {
  std::vector<Pose> out;
  Rng rng(5);
  while (out.size() < 16) {
    const Vec3 p(rng.uniform(-18, 18), rng.uniform(-13, 13), 1.0);
    const double yaw = rng.uniform(-3.14159, 3.14159);
    if (map::signedDistance(paperWorld().obstacles, p) > 0.5) out.push_back({p, yaw});
  }
  return out;
}

// Empty map with the given pixel stride (1 or 2; 2 is the default).
const FusedMap& emptyMap(int stride) {
  static const auto make = [](int s) {
    FusedMapOptions o;
    o.pixel_stride = s;
    return FusedMap(paperWorld().bounds, paperWorld().resolution_m, o);
  };
  static const FusedMap every = make(1);
  static const FusedMap half = make(2);
  return stride == 1 ? every : half;
}

std::vector<DepthImage> frames() {
  const DepthCamera cam;
  Rng rng(1);
  std::vector<DepthImage> out;
  for (const Pose& p : poses()) {
    out.push_back(cam.render(p.position, cameraRotation(p.yaw_rad), paperWorld().obstacles,
                             paperWorld().bounds, rng));
  }
  return out;
}

void BM_PerceptionRender(benchmark::State& state) {
  const DepthCamera cam;
  const std::vector<Pose> ps = poses();
  Rng rng(1);
  std::size_t n = 0;
  for (auto _ : state) {
    const Pose& p = ps[n++ % ps.size()];
    DepthImage img = cam.render(p.position, cameraRotation(p.yaw_rad), paperWorld().obstacles,
                                paperWorld().bounds, rng);
    benchmark::DoNotOptimize(img.depth_m.data());
  }
}
BENCHMARK(BM_PerceptionRender)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// Fusing a frame into a map that has not seen the area yet (worst case: everything new).
void BM_PerceptionFuse(benchmark::State& state) {
  const std::vector<DepthImage> imgs = frames();
  std::size_t n = 0;
  double visits = 0, updates = 0;
  FusedMap fm = emptyMap(static_cast<int>(
      state.range(0)));  // reset by copy-assignment: reuses the storage, no page faults
  for (auto _ : state) {
    state.PauseTiming();
    fm = emptyMap(static_cast<int>(state.range(0)));
    state.ResumeTiming();
    fm.fuseFrame(imgs[n++ % imgs.size()]);
    benchmark::ClobberMemory();
    visits += static_cast<double>(fm.stats().voxel_visits);
    updates += static_cast<double>(fm.stats().voxel_updates);
  }
  state.counters["visits"] = benchmark::Counter(visits, benchmark::Counter::kAvgIterations);
  state.counters["updates"] = benchmark::Counter(updates, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_PerceptionFuse)
    ->ArgName("stride")
    ->Arg(2)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_PerceptionEsdfUpdate(benchmark::State& state) {
  const std::vector<DepthImage> imgs = frames();
  std::size_t n = 0;
  double voxels = 0;
  FusedMap fm = emptyMap(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    state.PauseTiming();
    fm = emptyMap(static_cast<int>(state.range(0)));
    fm.fuseFrame(imgs[n++ % imgs.size()]);
    state.ResumeTiming();
    fm.updateDistanceField();
    benchmark::ClobberMemory();
    voxels += static_cast<double>(fm.stats().esdf_voxels);  // fresh map: this frame's box
  }
  state.counters["box_voxels"] = benchmark::Counter(voxels, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_PerceptionEsdfUpdate)
    ->ArgName("stride")
    ->Arg(2)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_PerceptionFrameTotal(benchmark::State& state) {
  const DepthCamera cam;
  const std::vector<Pose> ps = poses();
  Rng rng(1);
  std::size_t n = 0;
  FusedMap fm = emptyMap(static_cast<int>(
      state.range(0)));  // reset by copy-assignment: reuses the storage, no page faults
  for (auto _ : state) {
    state.PauseTiming();
    fm = emptyMap(static_cast<int>(state.range(0)));
    state.ResumeTiming();
    const Pose& p = ps[n++ % ps.size()];
    fm.integrate(cam.render(p.position, cameraRotation(p.yaw_rad), paperWorld().obstacles,
                            paperWorld().bounds, rng));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PerceptionFrameTotal)
    ->ArgName("stride")
    ->Arg(2)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// Steady state in flight: 2 m/s at 15 Hz (0.133 m per frame) along a straight line, the map
// accumulating; restarted (untimed) every 60 frames.
void BM_PerceptionFrameInFlight(benchmark::State& state) {
  const DepthCamera cam;
  Rng rng(1);
  // Positions along y = 0 with clearance (the line itself is not kept clear by the generator).
  std::vector<Vec3> line;
  for (int i = 0; i < 270; ++i) {
    const Vec3 p(-18.0 + i * 2.0 / 15.0, 0.0, 1.0);
    if (map::signedDistance(paperWorld().obstacles, p) > 0.3) line.push_back(p);
  }
  FusedMap fm = emptyMap(static_cast<int>(state.range(0)));
  int k = 0;
  for (auto _ : state) {
    if (k == 60) {
      state.PauseTiming();
      fm = emptyMap(static_cast<int>(state.range(0)));
      k = 0;
      state.ResumeTiming();
    }
    const Vec3& p = line[k % line.size()];
    ++k;
    fm.integrate(cam.render(p, cameraRotation(0.3 * std::sin(0.2 * k)), paperWorld().obstacles,
                            paperWorld().bounds, rng));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PerceptionFrameInFlight)
    ->ArgName("stride")
    ->Arg(2)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace swarmplan::perception
