// swarmplan plan SCENARIO.yaml --agent I --out DIR: one drone, receding-horizon replanning with
// perfect tracking; map.json, trajectories.jsonl, plan.png, timing.json.
#include <fmt/format.h>

#include <chrono>
#include <memory>
#include <string>

#include "commands.h"
#include "output_dir.h"
#include "swarmplan/common/atomic_file.h"
#include "swarmplan/common/stats.h"
#include "swarmplan/common/version.h"
#include "swarmplan/config/config_error.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/map/map_json.h"
#include "swarmplan/run/single_flight.h"
#include "swarmplan/traj/trajectory_msg.h"
#include "swarmplan/viz/top_view.h"

namespace swarmplan::apps {
namespace {

struct PlanArgs {
  std::string scenario;
  int agent = 0;
  std::string out = "out/plan";
};

nlohmann::json stats(const std::vector<double>& v) {
  return {{"median", median(v)},
          {"p90", quantile(v, 0.9)},
          {"p99", quantile(v, 0.99)},
          {"max", quantile(v, 1.0)},
          {"count", v.size()}};
}

}  // namespace

Command addPlanCommand(CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Fly one drone of a scenario alone from its start to its goal by receding-horizon "
      "replanning (Topo-PRM + B-spline optimization, perfect tracking, no dynamics). Writes "
      "DIR/map.json, trajectories.jsonl, plan.png (candidates thin, chosen bold) and timing.json");
  cmd->add_option("scenario", a->scenario, "Scenario YAML file")->required();
  cmd->add_option("--agent", a->agent, "Index of the drone to fly")
      ->check(FiniteRange(0, 100000))
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output directory")->capture_default_str();
  return [cmd, a]() {
    if (!cmd->parsed()) return -1;
    const config::Scenario s = config::loadScenario(a->scenario);
    if (a->agent < 0 || a->agent >= static_cast<int>(s.agents.size())) {
      throw config::ConfigError(fmt::format("--agent {} is out of range (allowed: 0..{})", a->agent,
                                            s.agents.size() - 1));
    }
    makeOutputDir(a->out);
    const auto clock = [] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
          .count();
    };
    const run::SingleFlight f = run::flySingle(s, a->agent, 0.01, clock);
    writeJson(a->out, "map.json", map::toJson(s.world));
    {
      AtomicFile out(a->out + "/trajectories.jsonl");
      std::uint64_t seq = 0;
      for (const auto& c : f.committed) {
        out.write(traj::toJsonString(traj::TrajectoryMsg::fromBspline(
                      c, a->agent, ++seq, traj::TrajectoryMsg::Kind::kCommitted, c.startTime(),
                      s.vehicle.radius_m)) +
                  "\n");
      }
      out.commit();
    }
    std::vector<double> total, front, opt, per_opt;
    nlohmann::json replans = nlohmann::json::array();
    for (const auto& p : f.plans) {
      total.push_back(p.timing.total_ms);
      front.push_back(p.timing.frontend_ms);
      opt.push_back(p.timing.optimize_ms);
      nlohmann::json cands = nlohmann::json::array();
      for (const auto& c : p.candidates) {
        if (c.optimized()) per_opt.push_back(c.optimize_ms);
        cands.push_back({{"pruned_by_peers", c.prunedByPeers()},
                         {"feasible", c.feasible()},
                         {"verdict", planner::toString(c.verdict)},
                         {"cost", c.cost},
                         {"optimize_ms", c.optimize_ms},
                         {"note", c.note}});
      }
      replans.push_back({{"status", planner::toString(p.status)},
                         {"topo_paths", p.topo_paths},
                         {"used_astar", p.used_astar},
                         {"chosen", p.chosen},
                         {"frontend_ms", p.timing.frontend_ms},
                         {"prune_ms", p.timing.prune_ms},
                         {"optimize_ms", p.timing.optimize_ms},
                         {"check_ms", p.timing.check_ms},
                         {"total_ms", p.timing.total_ms},
                         {"candidates", cands}});
    }
    nlohmann::json timing = {{"scenario", s.name},
                             {"agent", a->agent},
                             {"git_commit", gitCommit()},
                             {"reached_goal", f.reached_goal},
                             {"travel_time_s", f.travel_time_s},
                             {"min_clearance_m", f.min_clearance_m},
                             {"max_speed_mps", f.max_speed_mps},
                             {"max_acceleration_mps2", f.max_acceleration_mps2},
                             {"total_ms", stats(total)},
                             {"frontend_ms", stats(front)},
                             {"optimize_all_ms", stats(opt)},
                             {"optimize_each_ms", stats(per_opt)},
                             {"replans", replans}};
    // Failure reasons by class, as in sim's summary.json.
    nlohmann::json by_reason = nlohmann::json::object(), verdicts = nlohmann::json::object();
    for (const auto& r : replans) {
      const std::string st = r["status"].get<std::string>();
      if (st != planner::toString(planner::PlanStatus::kSuccess)) {
        by_reason[st] = by_reason.value(st, 0) + 1;
      }
      for (const auto& c : r["candidates"]) {
        const std::string v = c["verdict"].get<std::string>();
        verdicts[v] = verdicts.value(v, 0) + 1;
      }
    }
    timing["plan_failures_by_reason"] = by_reason;
    timing["candidate_verdicts"] = verdicts;
    writeJson(a->out, "timing.json", timing);
    viz::TopView view(s.world.bounds, 25.0);
    view.drawObstacles(s.world);
    for (const auto& p : f.plans) {
      for (const auto& c : p.candidates) {
        view.drawPath(c.path, viz::Rgb{0.6, 0.6, 0.9}, 0.8, 0.5);
      }
    }
    Path flown;
    for (const auto& smp : f.samples) flown.push_back(smp.position);
    view.drawPath(flown, viz::agentColor(a->agent), 3.0);
    view.drawStart(s.agents[a->agent].start, viz::agentColor(a->agent), std::to_string(a->agent));
    view.drawGoal(s.agents[a->agent].goal, viz::agentColor(a->agent));
    view.drawScaleBar();
    view.drawTitle(fmt::format(
        "{} agent {}: {} replans, reached {}, {:.1f} s, min clearance {:.2f} m", s.name, a->agent,
        f.plans.size(), f.reached_goal ? "yes" : "NO", f.travel_time_s, f.min_clearance_m));
    view.save(a->out + "/plan.png");
    fmt::print("plan: agent {} {} in {:.1f} s, {} replans, replan median {:.2f} ms p99 {:.2f} ms\n",
               a->agent, f.reached_goal ? "reached its goal" : "did NOT reach its goal",
               f.travel_time_s, f.plans.size(), median(total), quantile(total, 0.99));
    fmt::print("  wrote {0}/map.json {0}/trajectories.jsonl {0}/plan.png {0}/timing.json\n",
               a->out);
    return f.reached_goal ? 0 : 1;
  };
}

}  // namespace swarmplan::apps
