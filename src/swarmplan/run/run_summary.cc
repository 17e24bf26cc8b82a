#include "swarmplan/run/run_summary.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "swarmplan/analysis/states_csv.h"
#include "swarmplan/common/stats.h"
#include "swarmplan/common/version.h"
#include "swarmplan/map/map_json.h"
#include "swarmplan/setup/delay_parameters.h"

namespace swarmplan::run {
namespace {

nlohmann::json finiteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json metricsJson(const analysis::SwarmMetrics& m) {
  nlohmann::json agents = nlohmann::json::array();
  for (const auto& a : m.agents) {
    agents.push_back({{"id", a.id},
                      {"reached_goal", a.reached_goal},
                      {"travel_time_s", a.travel_time_s},
                      {"stops", a.stops},
                      {"path_length_m", a.path_length_m},
                      {"max_speed_mps", a.max_speed_mps},
                      {"min_obstacle_clearance_m", finiteOrNull(a.min_obstacle_clearance_m)},
                      {"obstacle_collision", a.obstacle_collision}});
  }
  return {{"collision_free", m.collisionFree()},
          {"collision_pairs", m.collision_pairs},
          {"obstacle_collision_free", m.obstacleCollisionFree()},
          {"all_reached_goal", m.allReachedGoal()},
          {"min_inter_agent_distance_m", finiteOrNull(m.min_inter_agent_distance_m)},
          {"mean_travel_time_s", m.meanTravelTime()},
          {"mean_stops", m.meanStops()},
          {"agents", agents}};
}

void addRunHeader(nlohmann::json& summary, const config::Scenario& s,
                  const std::string& compute_model, const std::vector<double>& compute_ms) {
  summary["scenario"] = s.name;
  summary["scenario_file"] = s.source_file;
  summary["mode"] = swarm::toString(s.delay_check.check.mode);
  summary["failure_rule"] = swarm::toString(s.delay_check.check.rule);
  summary["danger_set"] = swarm::toString(s.delay_check.check.danger_set);
  summary["seed"] = s.simulation.seed;
  summary["map_seed"] = s.map.generator ? s.map.generator->seed : 0;
  summary["network_seed"] = s.network.seed;
  summary["planner_seed"] = s.planner_seed;
  summary["delay_ms"] = s.network.delay_ms;
  summary["jitter_ms"] = s.network.jitter_ms;
  summary["loss_probability"] = s.network.loss_probability;
  summary["delta_dc_ms"] = setup::deltaDcS(s) * 1e3;  // δ_DC
  summary["t_max_ms"] = setup::tMaxS(s) * 1e3;        // t_max
  summary["compute_model"] = compute_model;
  summary["git_commit"] = gitCommit();
  summary["num_agents"] = s.agents.size();
  summary["compute_ms"] = {{"median", median(compute_ms)},
                           {"p90", quantile(compute_ms, 0.9)},
                           {"p99", quantile(compute_ms, 0.99)},
                           {"count", compute_ms.size()}};
}

nlohmann::json recomputeFromStates(const std::string& run_dir, const config::Scenario& s) {
  const map::WorldMap world = [&] {
    std::ifstream in(run_dir + "/map.json");
    if (!in) throw std::runtime_error(fmt::format("cannot open {}/map.json", run_dir));
    return map::worldFromJson(nlohmann::json::parse(in));
  }();
  std::vector<Vec3> goals;
  std::vector<double> radii;
  for (const auto& a : s.agents) {
    goals.push_back(a.goal);
    radii.push_back(s.vehicle.radius_m);
  }
  analysis::MetricsOptions mo;
  mo.goal_tolerance_m = s.simulation.goal_tolerance_m;
  analysis::MetricsAccumulator acc(goals, radii, &world.obstacles, mo);
  for (const auto& sample : analysis::readStatesCsv(run_dir + "/states.csv")) {
    acc.add(sample.t_s, sample.positions, sample.velocities);
  }
  return metricsJson(acc.result());
}

}  // namespace swarmplan::run
