#include "swarmplan/bench/aggregate.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <set>

#include "swarmplan/common/atomic_file.h"
#include "swarmplan/common/stats.h"

namespace swarmplan::bench {
namespace {

CellAggregate finishCell(const std::vector<const RunRecord*>& runs) {
  CellAggregate c;
  const RunRecord& first = *runs.front();
  c.scenario = first.scenario;
  c.delay_ms = first.delay_ms;
  c.mode = first.mode;
  c.perception = first.perception;
  c.delta_dc_ms = first.delta_dc_ms;
  c.num_agents = first.num_agents;
  c.n = static_cast<int>(runs.size());
  int obstacle_free = 0, reached = 0;
  std::vector<double> stops, travel, p99, rtf, dcs, cpus;
  double dc = 0.0, plan_cpu = 0.0, dc_cpu = 0.0;
  long replans = 0, plan_failures = 0, waiting = 0;
  for (const RunRecord* r : runs) {
    c.collision_free += r->collision_free ? 1 : 0;
    obstacle_free += r->obstacle_collision_free ? 1 : 0;
    reached += r->all_reached_goal ? 1 : 0;
    stops.push_back(r->mean_stops);
    travel.push_back(r->mean_travel_time_s);
    c.compute_ms_run_medians.push_back(r->compute_ms_median);
    p99.push_back(r->compute_ms_p99);
    rtf.push_back(r->real_time_factor);
    dc += static_cast<double>(r->delay_check_failures);
    plan_cpu += r->planning_cpu_s;
    dcs.push_back(static_cast<double>(r->delay_check_failures));
    cpus.push_back(r->planning_cpu_s);
    dc_cpu += r->delay_check_cpu_ms;
    replans += r->replans;
    plan_failures += r->plan_failures;
    waiting += r->waiting_plans;
    if (r->min_inter_agent_distance_m) {
      c.min_distance_m = std::min(c.min_distance_m.value_or(1e300), *r->min_inter_agent_distance_m);
    }
    if (r->peak_rss_mb)
      c.peak_rss_mb_max = std::max(c.peak_rss_mb_max.value_or(0.0), *r->peak_rss_mb);
  }
  c.collision_free_rate = wilsonInterval(c.collision_free, c.n);
  c.obstacle_free_rate = wilsonInterval(obstacle_free, c.n);
  c.reached_rate = wilsonInterval(reached, c.n);
  c.stops = meanInterval(stops);
  c.travel_time_s = meanInterval(travel);
  c.compute_ms_median = median(c.compute_ms_run_medians);
  c.compute_ms_p99 = median(p99);
  c.delay_check_failures_mean = dc / c.n;
  c.real_time_factor_mean = meanInterval(rtf).estimate;
  c.planning_cpu_s_mean = plan_cpu / c.n;
  c.delay_check_cpu_ms_mean = dc_cpu / c.n;
  c.delay_check_failures = meanInterval(dcs);
  c.planning_cpu_s = meanInterval(cpus);
  if (replans > 0) {
    c.replan_success_pct = 100.0 * static_cast<double>(replans - plan_failures) / replans;
    c.waiting_plan_pct = 100.0 * static_cast<double>(waiting) / replans;
  }
  return c;
}

std::string pct(const Interval& i) {
  return fmt::format("{:.0f} [{:.0f}, {:.0f}]", 100 * i.estimate, 100 * i.lo, 100 * i.hi);
}

std::string meanCi(const Interval& i, int digits) {
  return fmt::format("{:.{}f} ± {:.{}f}", i.estimate, digits, (i.hi - i.lo) / 2, digits);
}

}  // namespace

std::vector<CellAggregate> aggregate(const std::vector<RunRecord>& records) {
  std::vector<CellAggregate> cells;
  std::vector<const RunRecord*> group;
  for (const RunRecord& r : records) {
    if (!group.empty() &&
        !(r.scenario == group.front()->scenario && r.delay_ms == group.front()->delay_ms &&
          r.mode == group.front()->mode && r.perception == group.front()->perception)) {
      cells.push_back(finishCell(group));
      group.clear();
    }
    group.push_back(&r);
  }
  if (!group.empty()) cells.push_back(finishCell(group));
  return cells;
}

namespace {

constexpr std::size_t kMaxListedRuns = 100;  // per list; the rest are counted

/// The lists of runs that failed and of runs with a problem, after the tables.
void writeRunLists(std::ostream& out, const std::vector<RunRecord>& records,
                   const std::vector<FailedRun>& failed) {
  if (!failed.empty()) {
    out << fmt::format(
        "\n## Failed runs\n\n{} run(s) have no result and are in no row above:\n\n",
        failed.size());
    for (std::size_t i = 0; i < failed.size() && i < kMaxListedRuns; ++i) {
      out << fmt::format("- `{}`: {}\n", failed[i].run_dir, failed[i].reason);
    }
    if (failed.size() > kMaxListedRuns) {
      out << fmt::format("- ... and {} more\n", failed.size() - kMaxListedRuns);
    }
  }
  std::vector<std::string> bad;
  for (const auto& r : records) {
    std::string what;
    const auto add = [&what](bool good, const char* flag) {
      if (!good) what += (what.empty() ? "" : ", ") + std::string(flag);
    };
    add(r.collision_free, "collision");
    add(r.obstacle_collision_free, "obstacle collision");
    add(r.all_reached_goal, "not every drone at its goal");
    if (!what.empty()) bad.push_back(fmt::format("- `{}`: {}\n", r.run_dir, what));
  }
  if (bad.empty()) return;
  out << fmt::format(
      "\n## Runs with a collision or a drone short of its goal\n\n{} of {} runs:\n\n",
      bad.size(), records.size());
  for (std::size_t i = 0; i < bad.size() && i < kMaxListedRuns; ++i) out << bad[i];
  if (bad.size() > kMaxListedRuns) {
    out << fmt::format("- ... and {} more (results.csv has every run)\n",
                       bad.size() - kMaxListedRuns);
  }
}

}  // namespace

void writeTableMd(const std::string& path, const std::string& title,
                  const std::vector<CellAggregate>& cells, const std::vector<RunRecord>& records,
                  const std::vector<FailedRun>& failed) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  std::set<std::string> commits, models;
  for (const auto& r : records) {
    commits.insert(r.git_commit);
    models.insert(r.compute_model);
  }
  const auto join = [](const std::set<std::string>& s) {
    std::string o;
    for (const auto& x : s) o += (o.empty() ? "" : ", ") + x;
    return o;
  };
  out << fmt::format("# {}\n\n", title);
  out << fmt::format("{} runs; git commit(s): {}; compute model(s): {}.\n\n", records.size(),
                     join(commits), join(models));
  if (!failed.empty()) {
    out << fmt::format("**{} more run(s) failed and are in no row below** (listed at the end).\n\n",
                       failed.size());
  }
  out << "Collision-free: runs with no two drones closer than the sum of their radii at any "
         "sampled instant, % with a 95% Wilson interval. Stops and travel time: mean over runs of "
         "the per-run mean over drones, ± half-width of the 95% Student-t interval. Compute: "
         "median over runs of the per-run median (and p99) replan time as charged by the compute model; "
         "planning and DC CPU: measured thread CPU per run, summed over drones, of every plan call "
         "and of the delay check's tests. Replan success: % of all plan calls of the cell that "
         "returned a trajectory (waiting: % that were waiting plans). Obstacle-free and at-goal: "
         "% of runs without an obstacle collision / with every drone at its goal. A drone that "
         "never reaches its goal counts with travel time = the simulated time limit.\n";
  std::string scenario;
  for (const auto& c : cells) {
    if (c.scenario != scenario) {
      scenario = c.scenario;
      out << fmt::format("\n## {} ({} drones)\n\n", c.scenario, c.num_agents);
      out << "| delay ms | mode | perception | δ_DC ms | n | collision-free % [95% CI] | stops | "
             "travel time s "
             "| "
             "compute median ms | compute p99 ms | obstacle-free % | at goal % | min dist m | "
             "DC failures/run | planning CPU s/run | DC CPU ms/run | replan success % | waiting % | RTF | "
             "peak RSS MB |\n";
      out << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    }
    out << fmt::format(
        "| {:g} | {} | {} | {:g} | {} | {} | {} | {} | {:.2f} | {:.2f} | {:.0f} | {:.0f} | {} | "
        "{:.1f} | {:.2f} | {:.2f} | {:.1f} | {:.1f} | {:.2f} | {} |\n",
        c.delay_ms, c.mode, c.perception, c.delta_dc_ms, c.n, pct(c.collision_free_rate),
        meanCi(c.stops, 3), meanCi(c.travel_time_s, 2), c.compute_ms_median, c.compute_ms_p99,
        100 * c.obstacle_free_rate.estimate, 100 * c.reached_rate.estimate,
        c.min_distance_m ? fmt::format("{:.3f}", *c.min_distance_m) : "-",
        c.delay_check_failures_mean, c.planning_cpu_s_mean, c.delay_check_cpu_ms_mean,
        c.replan_success_pct, c.waiting_plan_pct, c.real_time_factor_mean,
        c.peak_rss_mb_max ? fmt::format("{:.0f}", *c.peak_rss_mb_max) : "-");
  }
  writeRunLists(out, records, failed);
  file.commit();
}

}  // namespace swarmplan::bench
