// Micro-benchmarks of the back end: one full optimization, B-spline evaluation, a fit.
#include <benchmark/benchmark.h>

#include <limits>
#include <vector>

#include "swarmplan/map/distance_field.h"
#include "swarmplan/optim/bspline_optimizer.h"
#include "swarmplan/optim/trajectory_checks.h"
#include "swarmplan/optim/trajectory_cost.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace {

using swarmplan::Vec3;
using swarmplan::traj::KinematicState;
using swarmplan::traj::PeerTrajectory;
using swarmplan::traj::UniformBspline;

class TwoSpheres : public swarmplan::map::DistanceField {
 public:
  [[nodiscard]] double distance(const Vec3& p) const override {
    Vec3 g;
    return distanceAndGradient(p, &g);
  }
  double distanceAndGradient(const Vec3& p, Vec3* grad) const override {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [c, r] : spheres_) {
      const Vec3 d = p - c;
      const double n = d.norm();
      if (n - r < best) {
        best = n - r;
        *grad = n > 1e-12 ? Vec3(d / n) : Vec3::UnitX();
      }
    }
    return best;
  }

 private:
  std::vector<std::pair<Vec3, double>> spheres_{{Vec3(2.5, 0.2, 1.0), 0.6},
                                                {Vec3(5.0, -0.3, 1.0), 0.5}};
};

UniformBspline line(const Vec3& a, const Vec3& b, double t0, double speed) {
  swarmplan::traj::PathFitOptions fit;
  fit.nominal_speed_mps = speed;
  return swarmplan::traj::pathToBspline({a, b}, KinematicState{a, Vec3::Zero(), Vec3::Zero()}, t0,
                                        fit);
}

void BM_OptimizeTwoSpheresOnePeer(benchmark::State& state) {
  const TwoSpheres field;
  const UniformBspline initial = line(Vec3(0, 0, 1), Vec3(7, 0, 1), 0.0, 1.5);
  const std::vector<PeerTrajectory> peers{
      {line(Vec3(7, 0.1, 1), Vec3(0, 0.1, 1), 0.0, 1.5), 0.2, 1}};
  swarmplan::optim::OptimizerOptions options;
  options.max_evaluations = static_cast<int>(state.range(0));
  options.lbfgs_memory = static_cast<int>(state.range(1));
  const swarmplan::optim::BsplineOptimizer optimizer(options);
  int evaluations = 0;
  int usable = 0;
  for (auto _ : state) {
    const auto r = optimizer.optimize(initial, &field, peers, Vec3(7, 0, 1));
    evaluations += r.evaluations;
    usable += r.usable() ? 1 : 0;
    benchmark::DoNotOptimize(r.cost.total);
  }
  const auto r = optimizer.optimize(initial, &field, peers, Vec3(7, 0, 1));
  state.counters["min_clearance_m"] =
      swarmplan::optim::checkClearance(r.spline, field, 0).min_clearance_m;
  state.counters["min_swarm_margin_m"] =
      swarmplan::optim::checkSeparation(r.spline, peers, 0.2, 0.6, 0.0, 4.0).min_margin_m;
  state.counters["max_v_mps"] = r.max_velocity_mps;
  state.counters["max_a_mps2"] = r.max_acceleration_mps2;
  state.counters["control_points"] = initial.numControlPoints();
  state.counters["evals_per_solve"] =
      benchmark::Counter(evaluations, benchmark::Counter::kAvgIterations);
  state.counters["usable_rate"] = benchmark::Counter(usable, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_OptimizeTwoSpheresOnePeer)
    ->ArgNames({"max_evals", "memory"})
    ->Args({200, 10})
    ->Args({150, 6})
    ->Args({100, 6})
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_CostAndGradient(benchmark::State& state) {
  const TwoSpheres field;
  const UniformBspline s = line(Vec3(0, 0, 1), Vec3(7, 0, 1), 0.0, 1.5);
  const std::vector<PeerTrajectory> peers{
      {line(Vec3(7, 0.1, 1), Vec3(0, 0.1, 1), 0.0, 1.5), 0.2, 1}};
  swarmplan::optim::TrajectoryCost cost({}, &field, peers, Vec3(7, 0, 1));
  cost.prepare(s);
  Eigen::Matrix3Xd grad;
  for (auto _ : state) benchmark::DoNotOptimize(cost.evaluate(s, &grad));
}
BENCHMARK(BM_CostAndGradient)->Unit(benchmark::kNanosecond);

void BM_BsplinePosition(benchmark::State& state) {
  const UniformBspline s = line(Vec3(0, 0, 1), Vec3(7, 0, 1), 0.0, 1.5);
  double t = 0.0;
  const double step = s.duration() / 997.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.position(t));
    t += step;
    if (t > s.endTime()) t = 0.0;
  }
}
BENCHMARK(BM_BsplinePosition)->Unit(benchmark::kNanosecond);

void BM_BsplineAcceleration(benchmark::State& state) {
  const UniformBspline s = line(Vec3(0, 0, 1), Vec3(7, 0, 1), 0.0, 1.5);
  double t = 0.0;
  const double step = s.duration() / 997.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.acceleration(t));
    t += step;
    if (t > s.endTime()) t = 0.0;
  }
}
BENCHMARK(BM_BsplineAcceleration)->Unit(benchmark::kNanosecond);

void BM_PathToBspline(benchmark::State& state) {
  const swarmplan::Path path{Vec3(0, 0, 1), Vec3(3, 1, 1), Vec3(6, -1, 1.5), Vec3(9, 0, 1)};
  const KinematicState start{Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3::Zero()};
  for (auto _ : state) {
    const UniformBspline s = swarmplan::traj::pathToBspline(path, start, 0.0);
    benchmark::DoNotOptimize(s.controlPoints().data());
    state.counters["control_points"] = s.numControlPoints();
  }
}
BENCHMARK(BM_PathToBspline)->Unit(benchmark::kMicrosecond);

}  // namespace
