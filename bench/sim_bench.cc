// Hot paths of the simulator: one RK4 step, one controller update, and the simulated network.
#include <benchmark/benchmark.h>

#include <cmath>

#include "swarmplan/comm/sim_network.h"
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

}  // namespace
}  // namespace swarmplan
