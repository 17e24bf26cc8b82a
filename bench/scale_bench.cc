// The spatial indexes behind 10 to 1000 drones (docs/design.md, "10 to 1000 drones"): the grid
// query that finds a sender's neighbours within the radio range, against the loop over every
// drone; the obstacle clearance through the obstacle grid against the whole list; a broadcast
// with a radio range; the PeerStore taking a message out of range and one in range. Drones sit
// as in the scale scenes: a 40 m wide strip, 3 m of it per drone, 1.25 obstacles per 10 m^2.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "swarmplan/comm/sim_network.h"
#include "swarmplan/common/spatial_grid.h"
#include "swarmplan/map/obstacles.h"
#include "swarmplan/sim/obstacle_index.h"
#include "swarmplan/swarm/peer_store.h"

namespace swarmplan {
namespace {

constexpr double kRangeM = 75.0;

std::vector<Vec3> strip(int n, std::uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  const double half_y = 1.5 * n;
  std::uniform_real_distribution<double> x(-20.0, 20.0), y(-half_y, half_y);
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) p.emplace_back(x(rng), y(rng), 1.0);
  return p;
}

/// Neighbours within the radio range of one drone through the grid (built once per period in
/// the simulator; the build is timed separately below). items = queries.
void BM_PointGridRangeQuery(benchmark::State& state) {
  const std::vector<Vec3> p = strip(static_cast<int>(state.range(0)));
  PointGrid grid(kRangeM);
  grid.build(p);
  std::size_t q = 0, found = 0;
  for (auto _ : state) {
    const Vec3& c = p[q++ % p.size()];
    grid.queryRadius(c, kRangeM, [&](int id) {
      if ((p[static_cast<std::size_t>(id)] - c).squaredNorm() <= kRangeM * kRangeM) ++found;
    });
  }
  benchmark::DoNotOptimize(found);
  state.SetItemsProcessed(state.iterations());
  state.counters["neighbours"] = static_cast<double>(found) / static_cast<double>(q);
}
BENCHMARK(BM_PointGridRangeQuery)->Arg(100)->Arg(1000)->Arg(10000);

/// The same answer by testing every drone.
void BM_AllDronesRangeQuery(benchmark::State& state) {
  const std::vector<Vec3> p = strip(static_cast<int>(state.range(0)));
  std::size_t q = 0, found = 0;
  for (auto _ : state) {
    const Vec3& c = p[q++ % p.size()];
    for (const Vec3& o : p) found += (o - c).squaredNorm() <= kRangeM * kRangeM ? 1 : 0;
  }
  benchmark::DoNotOptimize(found);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AllDronesRangeQuery)->Arg(100)->Arg(1000)->Arg(10000);

/// Rebuilding the grid over every drone (once per control period with a radio range).
void BM_PointGridBuild(benchmark::State& state) {
  const std::vector<Vec3> p = strip(static_cast<int>(state.range(0)));
  PointGrid grid(kRangeM);
  for (auto _ : state) {
    grid.build(p);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_PointGridBuild)->Arg(100)->Arg(1000);

std::vector<map::Obstacle> forest(int drones) {
  std::mt19937_64 rng(2);
  const double half_y = 1.5 * drones;
  std::uniform_real_distribution<double> x(-20.0, 20.0), y(-half_y, half_y), s(0.4, 1.2);
  std::vector<map::Obstacle> o;
  for (int i = 0; i < 15 * drones; ++i) {
    if (i % 3 == 2) {
      o.emplace_back(map::Cylinder{Vec2(x(rng), y(rng)), 0.5 * s(rng), 0.0, 2.0});
    } else {
      const Vec3 lo(x(rng), y(rng), 0.0);
      o.emplace_back(map::Box{lo, lo + Vec3(s(rng), s(rng), 2.0)});
    }
  }
  return o;
}

/// One drone's obstacle clearance (the simulator's metrics, every control period) through the
/// obstacle grid; Arg: drones (15 obstacles per drone). items = queries.
void BM_ObstacleIndexClearance(benchmark::State& state) {
  const auto obstacles = forest(static_cast<int>(state.range(0)));
  const sim::ObstacleIndex index(obstacles);
  const std::vector<Vec3> p = strip(static_cast<int>(state.range(0)), 3);
  std::size_t q = 0;
  double sum = 0.0;
  for (auto _ : state) sum += index.signedDistance(p[q++ % p.size()]);
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ObstacleIndexClearance)->Arg(100)->Arg(1000);

/// The same over the whole list (map::signedDistance).
void BM_ObstacleListClearance(benchmark::State& state) {
  const auto obstacles = forest(static_cast<int>(state.range(0)));
  const std::vector<Vec3> p = strip(static_cast<int>(state.range(0)), 3);
  std::size_t q = 0;
  double sum = 0.0;
  for (auto _ : state) sum += map::signedDistance(obstacles, p[q++ % p.size()]);
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ObstacleListClearance)->Arg(100)->Arg(1000);

/// One broadcast among N drones with the 75 m radio range, then popping what is due (the
/// simulator's per-message network work). items = sends.
void BM_SimNetworkBroadcastInRange(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  comm::SimNetworkOptions o{.default_link = comm::LinkModel{.fixed_delay_s = 0.05}, .seed = 3};
  o.range_m = state.range(1) != 0 ? kRangeM : o.range_m;
  comm::SimNetwork<int> net(o);
  for (int i = 0; i < n; ++i) net.addAgent(i);
  net.setPositions(strip(n));
  double t = 0.0;
  int sender = 0;
  std::size_t delivered = 0;
  for (auto _ : state) {
    net.send(sender, t, sender);
    sender = (sender + 1) % n;
    t += 1e-3;
    delivered += net.popDue(t).size();
  }
  benchmark::DoNotOptimize(delivered);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SimNetworkBroadcastInRange)
    ->ArgNames({"drones", "range"})
    ->Args({100, 0})
    ->Args({100, 1})
    ->Args({1000, 0})
    ->Args({1000, 1});

/// PeerStore::accept of a committed message out of range (not stored) and in range (stored),
/// with the range rule of the scale scenes (reach 25.3 m). items = messages.
void BM_PeerStoreAccept(benchmark::State& state) {
  const bool far = state.range(0) != 0;
  swarm::PeerStoreOptions o;
  o.range.reach_m = 25.3;
  o.range.margin_m = 0.7;
  o.check.v_max_mps = 2.0;
  o.check.a_max_mps2 = 4.0;
  swarm::PeerStore store(0, o);
  std::vector<Vec3> own(4, Vec3(0, 0, 1));
  store.observeOwn(traj::UniformBspline(own, 0.0, 0.15), 0.0);
  std::vector<Vec3> q;
  const double x0 = far ? 60.0 : 5.0;
  for (int i = 0; i < 40; ++i) q.emplace_back(x0 + 0.2 * i, 1.0, 1.0);  // 1.3 m/s east
  const traj::UniformBspline peer(q, 0.0, 0.15);
  auto msg =
      traj::TrajectoryMsg::fromBspline(peer, 1, 0, traj::TrajectoryMsg::Kind::kCommitted, 0.0, 0.2);
  double t = 0.0;
  for (auto _ : state) {
    t += 0.1;  // within the rate limit (40 per s)
    ++msg.seq;
    msg.stamp_s = msg.start_time_s = t;
    benchmark::DoNotOptimize(store.accept(msg, t));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PeerStoreAccept)->ArgName("out_of_range")->Arg(1)->Arg(0);

}  // namespace
}  // namespace swarmplan
