// Hot paths of the simulator: one RK4 step, one controller update, the simulated network, and
// the parallel swarm loop (a whole scale_10 flight on 1 and 2 threads).
#include <benchmark/benchmark.h>

#include <cmath>

#include "swarmplan/comm/sim_network.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/run/scenario_run.h"
#include "swarmplan/sim/quadrotor_dynamics.h"
#include "swarmplan/sim/se3_controller.h"

namespace swarmplan {
namespace {

sim::FlatReference circle(double t) {
  const double r = 2.0, w = 0.75;
  sim::FlatReference ref;
  ref.position = Vec3(r * std::cos(w * t), r * std::sin(w * t), 1.0);
  ref.velocity = Vec3(-r * w * std::sin(w * t), r * w * std::cos(w * t), 0.0);
  ref.acceleration = Vec3(-r * w * w * std::cos(w * t), -r * w * w * std::sin(w * t), 0.0);
  ref.jerk = Vec3(r * w * w * w * std::sin(w * t), -r * w * w * w * std::cos(w * t), 0.0);
  ref.yaw = 0.3;
  ref.yaw_rate = 0.1;
  return ref;
}

void BM_Rk4Step(benchmark::State& state) {
  const sim::QuadrotorDynamics dyn;
  sim::QuadState s;
  s.angular_velocity = Vec3(0.3, -0.2, 0.1);
  const sim::QuadInput u{dyn.params().mass_kg * dyn.params().gravity_mps2, Vec3(1e-4, 0, 0)};
  for (auto _ : state) {
    s = dyn.step(s, u, 1e-3);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_Rk4Step);

void BM_ControllerUpdate(benchmark::State& state) {
  const sim::Se3Controller ctrl;
  sim::QuadState s;
  s.position = Vec3(2.05, 0.02, 0.98);
  const sim::FlatReference ref = circle(0.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(s);
    sim::Se3ControllerOutput out = ctrl.compute(s, ref);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ControllerUpdate);

/// The simulator's inner loop: controller then one RK4 step, tracking a circle.
void BM_ControllerPlusRk4Step(benchmark::State& state) {
  const sim::QuadrotorDynamics dyn;
  const sim::Se3Controller ctrl;
  sim::QuadState s;
  s.position = circle(0.0).position;
  double t = 0.0;
  const double dt = 2e-3;
  for (auto _ : state) {
    const sim::Se3ControllerOutput out = ctrl.compute(s, circle(t));
    s = dyn.step(s, out.input, dt);
    t += dt;
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_ControllerPlusRk4Step);

/// Broadcast among N agents with jitter and loss, popping every 1 ms; items = delivered copies.
void BM_SimNetworkBroadcastAndPop(benchmark::State& state) {
  const int agents = static_cast<int>(state.range(0));
  comm::SimNetwork<int> net(comm::SimNetworkOptions{
      .default_link = comm::LinkModel{.fixed_delay_s = 0.05,
                                      .jitter_s = 0.02,
                                      .jitter_kind = comm::JitterKind::kUniform,
                                      .loss_probability = 0.05},
      .seed = 3});
  for (int i = 0; i < agents; ++i) net.addAgent(i);
  double t = 0.0;
  std::int64_t delivered = 0;
  int sender = 0;
  for (auto _ : state) {
    net.send(sender, t, sender);
    sender = (sender + 1) % agents;
    t += 1e-3;
    delivered += static_cast<std::int64_t>(net.popDue(t).size());
  }
  state.SetItemsProcessed(delivered);
  state.counters["copies_per_send"] = static_cast<double>(agents - 1);
}
BENCHMARK(BM_SimNetworkBroadcastAndPop)->Arg(3)->Arg(10)->Arg(32);

/// The swarm loop (sim::SwarmWorld) on N threads: 4 simulated seconds of scale_10 (cdd, 100 ms,
/// fixed compute; the same flight for every N), nothing written. Wall time (real_time_factor
/// counter: simulated / wall seconds); compare the two Args for the speed-up.
void BM_SwarmWorldScale10(benchmark::State& state) {
  config::Scenario s =
      config::loadScenario(SWARMPLAN_SOURCE_DIR "/configs/scenarios/scale_10.yaml");
  s.network.delay_ms = 100.0;
  s.simulation.compute_model = config::ComputeModel::kFixed;
  s.simulation.time_limit_s = 4.0;
  run::RunOptions ro;
  ro.threads = static_cast<int>(state.range(0));
  double sim_s = 0.0;
  for (auto _ : state) {
    const run::RunOutcome out = run::runSimulation(s, ro);
    sim_s += out.result.sim_time_s;
  }
  state.counters["real_time_factor"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SwarmWorldScale10)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace swarmplan
