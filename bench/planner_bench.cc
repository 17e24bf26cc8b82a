// One whole replan (Planner::plan: Topo-PRM, Algorithm 1, candidate optimizations, CHECK) as the
// swarm simulator calls it: the requests are recorded from a simulated run of paper_table1 (cdd,
// 100 ms delay, fixed compute model) and replayed round-robin, with their peers. The per-call
// quantiles are thread CPU times, so they hold on a loaded machine.
#include <benchmark/benchmark.h>

#include <ctime>
#include <string>
#include <vector>

#include "swarmplan/common/stats.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/planner/planner.h"
#include "swarmplan/run/scenario_run.h"
#include "swarmplan/setup/drone_options.h"
#include "swarmplan/setup/world_maps.h"

namespace swarmplan {
namespace {

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

struct RecordedReplans {
  config::Scenario scenario;
  setup::WorldMaps maps;
  std::vector<planner::PlanRequest> requests;

  explicit RecordedReplans(const char* file)
      : scenario(
            config::loadScenario(std::string(SWARMPLAN_SOURCE_DIR "/configs/scenarios/") + file)),
        maps(setup::buildMaps(scenario)) {
    config::Scenario s = scenario;
    s.network.delay_ms = 100.0;
    s.simulation.compute_model = config::ComputeModel::kFixed;
    run::RunOptions ro;
    ro.plan_requests = &requests;
    run::runSimulation(s, ro);
  }
};

/// Replays `recorded` round-robin (args: stop_after_feasible, max evaluations per plan, waiting
/// plans L7 on/off). Counters: per-call thread CPU quantiles, the share of calls that returned a
/// trajectory (success) and of those that were waiting plans (waiting).
void replay(benchmark::State& state, const RecordedReplans& recorded) {
  planner::PlannerOptions popt = setup::plannerOptions(recorded.scenario);
  popt.stop_after_feasible = static_cast<int>(state.range(0));       // 0: every candidate
  popt.max_evaluations_per_plan = static_cast<int>(state.range(1));  // 0: no bound
  if (state.range(2) == 0) popt.pipeline.remove(planner::CandidateSource::kWaiting);
  planner::Planner planner(popt, recorded.maps.inflated.get(), recorded.maps.esdf.get());
  planner.setCheckField(recorded.maps.exact.get());
  std::vector<double> cpu_ms;
  std::size_t i = 0, ok = 0, optimized = 0, waiting = 0;
  for (auto _ : state) {
    const planner::PlanRequest& r = recorded.requests[i++ % recorded.requests.size()];
    const double t0 = threadCpuMs();
    planner::PlanResult res = planner.plan(r);
    cpu_ms.push_back(threadCpuMs() - t0);
    ok += res.ok() ? 1 : 0;
    waiting += res.ok() && res.waiting ? 1 : 0;
    for (const auto& c : res.candidates) optimized += c.optimized() ? 1 : 0;
    benchmark::DoNotOptimize(res);
  }
  const auto n = static_cast<double>(cpu_ms.size());
  state.counters["median_ms"] = quantile(cpu_ms, 0.5);
  state.counters["p99_ms"] = quantile(cpu_ms, 0.99);
  state.counters["success"] = static_cast<double>(ok) / n;
  state.counters["waiting"] = static_cast<double>(waiting) / n;
  state.counters["optimized"] = static_cast<double>(optimized) / n;
  state.counters["requests"] = static_cast<double>(recorded.requests.size());
}

void BM_ReplanPaperTable1(benchmark::State& state) {
  static const RecordedReplans recorded("paper_table1.yaml");
  replay(state, recorded);
}

/// A crowd: RMADER's circle with staggered starts (live_circle10, cdd, 100 ms), every replan of
/// its ten drones, most of them next to peers at the centre.
void BM_ReplanCrowded(benchmark::State& state) {
  static const RecordedReplans recorded("live_circle10.yaml");
  replay(state, recorded);
}
BENCHMARK(BM_ReplanCrowded)
    ->ArgNames({"stop_after_feasible", "max_evals", "waiting"})
    ->Args({0, 0, 1})
    ->Args({1, 900, 0})  // the default without waiting plans (L7)
    ->Args({1, 900, 1})  // the default
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1000);

BENCHMARK(BM_ReplanPaperTable1)
    ->ArgNames({"stop_after_feasible", "max_evals", "waiting"})
    ->Args({0, 0, 1})  // the paper's back end: every candidate, no bound
    ->Args({0, 900, 1})
    ->Args({2, 900, 1})
    ->Args({1, 900, 0})  // the default without waiting plans (L7)
    ->Args({1, 900, 1})  // the default
    ->Unit(benchmark::kMillisecond)
    ->Iterations(400);

}  // namespace
}  // namespace swarmplan
