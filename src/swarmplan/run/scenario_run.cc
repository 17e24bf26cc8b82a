#include "swarmplan/run/scenario_run.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "swarmplan/analysis/flight_metrics.h"
#include "swarmplan/analysis/states_csv.h"
#include "swarmplan/common/stats.h"
#include "swarmplan/common/version.h"
#include "swarmplan/map/map_json.h"
#include "swarmplan/planner/recording_planner.h"
#include "swarmplan/run/perception_run.h"
#include "swarmplan/traj/trajectory_msg.h"
#include "swarmplan/viz/top_view.h"

namespace swarmplan::run {
namespace {

double wallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Writes states.csv and trajectories.jsonl as the run goes, and keeps the flown paths.
class FileRecorder final : public sim::SwarmRecorder {
 public:
  FileRecorder(const std::string& dir, const RunOptions& o, std::size_t agents) : paths(agents) {
    if (dir.empty()) return;
    if (o.write_states) {
      states_.open(dir + "/states.csv");
      if (!states_) throw std::runtime_error(fmt::format("cannot write {}/states.csv", dir));
      analysis::writeStatesHeader(states_);
    }
    if (o.write_trajectories) {
      trajs_.open(dir + "/trajectories.jsonl");
      if (!trajs_) throw std::runtime_error(fmt::format("cannot write {}/trajectories.jsonl", dir));
    }
  }
  void onState(const analysis::StateSample& s) override {
    if (states_.is_open()) analysis::writeStates(states_, s);
    for (std::size_t i = 0; i < s.positions.size(); ++i) {
      if (paths[i].empty() || (paths[i].back() - s.positions[i]).norm() > 0.02) {
        paths[i].push_back(s.positions[i]);
      }
    }
  }
  void onPublish(const traj::TrajectoryMsg& msg) override {
    if (trajs_.is_open()) trajs_ << traj::toJsonString(msg) << '\n';
  }
  std::vector<Path> paths;

 private:
  std::ofstream states_;
  std::ofstream trajs_;
};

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
                      {"min_obstacle_clearance_m", std::isfinite(a.min_obstacle_clearance_m)
                                                       ? nlohmann::json(a.min_obstacle_clearance_m)
                                                       : nlohmann::json(nullptr)},
                      {"obstacle_collision", a.obstacle_collision}});
  }
  return {{"collision_free", m.collisionFree()},
          {"collision_pairs", m.collision_pairs},
          {"obstacle_collision_free", m.obstacleCollisionFree()},
          {"all_reached_goal", m.allReachedGoal()},
          {"min_inter_agent_distance_m", std::isfinite(m.min_inter_agent_distance_m)
                                             ? nlohmann::json(m.min_inter_agent_distance_m)
                                             : nlohmann::json(nullptr)},
          {"mean_travel_time_s", m.meanTravelTime()},
          {"mean_stops", m.meanStops()},
          {"agents", agents}};
}

void drawFlight(const config::Scenario& s, const std::vector<Path>& paths, const std::string& file,
                const std::string& title) {
  viz::TopView view(s.world.bounds, 25.0);
  view.drawObstacles(s.world);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    view.drawPath(paths[i], viz::agentColor(static_cast<int>(i)), 2.5);
  }
  for (const auto& a : s.agents) {
    view.drawStart(a.start, viz::agentColor(a.id), std::to_string(a.id));
    view.drawGoal(a.goal, viz::agentColor(a.id));
  }
  view.drawScaleBar();
  view.drawTitle(title);
  view.save(file);
}

WorldMaps buildMaps(const map::WorldMap& world, double inflation_m) {
  WorldMaps m;
  m.inflated = std::make_unique<map::OccupancyGrid>(map::rasterize(world, inflation_m));
  m.esdf = std::make_unique<map::Esdf>(map::rasterize(world, 0.0));
  m.exact = std::make_unique<map::ObstacleField>(world.obstacles, world.bounds);
  return m;
}

double maxNetworkDelayS(const config::NetworkSpec& net) {
  const double jitter = net.jitter == config::JitterKind::kNone     ? 0.0
                        : net.jitter == config::JitterKind::kNormal ? 3.0 * net.jitter_ms
                                                                    : net.jitter_ms;
  return (net.delay_ms + jitter) * 1e-3;
}

double deltaDcS(const config::Scenario& s) {
  if (s.planner.mode == swarm::DelayMode::kNone) return 0.0;
  if (s.planner.delta_dc_ms) return *s.planner.delta_dc_ms * 1e-3;
  return maxNetworkDelayS(s.network) + 0.05;
}

double tMaxS(const config::Scenario& s) {
  if (s.planner.t_max_ms) return *s.planner.t_max_ms * 1e-3;
  return s.planner.horizon_m / s.vehicle.v_max_mps;
}

planner::PlannerOptions plannerOptions(const config::Scenario& s) {
  planner::PlannerOptions p;
  p.radius_m = s.vehicle.radius_m;
  p.safety_margin_m = s.planner.safety_margin_m;
  p.topo.max_paths = s.planner.max_topo_paths;
  p.stop_after_feasible = s.planner.stop_after_feasible;
  // With perception the CHECK runs on the drone's voxel map, which needs the allowance.
  if (s.perception.enabled) {
    const double allowance = s.perception.check_allowance_m.value_or(0.5 * s.world.resolution_m);
    p.obstacle_margin_m += allowance;
    // A drone the map shows closer than that (it braked there, or the map grew around it) may
    // leave at its present clearance down to its radius: stuck there it would never get home.
    p.obstacle_floor_margin_m = 0.0;
  }
  p.astar.max_expansions = 60000;  // bounds a failing replan's latency
  p.optimizer.cost.v_max_mps = s.vehicle.v_max_mps;
  p.optimizer.cost.a_max_mps2 = s.vehicle.a_max_mps2;
  p.optimizer.cost.own_radius_m = s.vehicle.radius_m;
  auto& c = p.optimizer.cost;
  c.lambda_smooth = s.planner.lambda_smooth;
  c.lambda_obstacle = s.planner.lambda_obstacle;
  c.lambda_feasibility = s.planner.lambda_feasibility;
  c.lambda_swarm = s.planner.lambda_swarm;
  c.lambda_terminal = s.planner.lambda_terminal;
  c.safe_distance_m = s.planner.obstacle_safe_distance_m;
  c.swarm_margin_m = s.planner.swarm_margin_m;
  p.nominal_speed_mps = s.planner.nominal_speed_fraction * s.vehicle.v_max_mps;
  p.nominal_accel_mps2 = 0.6 * s.vehicle.a_max_mps2;
  return p;
}

swarm::AgentOptions agentOptions(const config::Scenario& s, int id) {
  swarm::AgentOptions a;
  a.id = id;
  a.goal = s.agents.at(static_cast<std::size_t>(id)).goal;
  a.radius_m = s.vehicle.radius_m;
  a.v_max_mps = s.vehicle.v_max_mps;
  a.mode = s.planner.mode;
  a.failure_rule = s.planner.failure_rule;
  a.delta_dc_s = deltaDcS(s);
  a.t_max_s = tMaxS(s);
  a.replan_period_s = s.planner.replan_period_s;
  a.horizon_m = s.planner.horizon_m;
  a.knot_span_s = plannerOptions(s).knot_span_s;
  const bool fixed = s.simulation.compute_model == config::ComputeModel::kFixed;
  a.plan_budget_s = fixed ? s.simulation.fixed_compute_ms * 1e-3 + 1e-3 : 0.05;
  a.goal_tolerance_m = s.simulation.goal_tolerance_m;
  a.separation_m = 2.0 * s.vehicle.radius_m + s.planner.safety_margin_m;
  a.brake_decel_mps2 = s.perception.brake_decel_mps2;
  a.stall_time_s = s.planner.stall_time_s;
  a.detour_angle_deg = s.planner.detour_angle_deg;
  a.detour_time_s = s.planner.detour_time_s;
  a.seed = (s.planner.seed * 7919ULL + static_cast<std::uint64_t>(id)) ^ (s.simulation.seed << 20);
  return a;
}

void addRunHeader(nlohmann::json& summary, const config::Scenario& s,
                  const std::string& compute_model, const std::vector<double>& compute_ms) {
  summary["scenario"] = s.name;
  summary["scenario_file"] = s.source_file;
  summary["mode"] = swarm::toString(s.planner.mode);
  summary["failure_rule"] = swarm::toString(s.planner.failure_rule);
  summary["seed"] = s.simulation.seed;
  summary["map_seed"] = s.map.generator ? s.map.generator->seed : 0;
  summary["network_seed"] = s.network.seed;
  summary["planner_seed"] = s.planner.seed;
  summary["delay_ms"] = s.network.delay_ms;
  summary["jitter_ms"] = s.network.jitter_ms;
  summary["loss_probability"] = s.network.loss_probability;
  summary["delta_dc_ms"] = deltaDcS(s) * 1e3;
  summary["t_max_ms"] = tMaxS(s) * 1e3;
  summary["compute_model"] = compute_model;
  summary["git_commit"] = gitCommit();
  summary["num_agents"] = s.agents.size();
  summary["compute_ms"] = {{"median", median(compute_ms)},
                           {"p90", quantile(compute_ms, 0.9)},
                           {"p99", quantile(compute_ms, 0.99)},
                           {"count", compute_ms.size()}};
}

RunOutcome runSimulation(const config::Scenario& s, const RunOptions& options) {
  const double wall_start = wallSeconds();
  const WorldMaps maps = buildMaps(s.world, s.vehicle.radius_m + s.planner.safety_margin_m);
  const bool fixed = s.simulation.compute_model == config::ComputeModel::kFixed;
  const double fixed_s = s.simulation.fixed_compute_ms * 1e-3;
  swarm::ComputeTimeModel compute = [fixed, fixed_s](const planner::PlanResult& r) {
    return fixed ? fixed_s : r.timing.total_ms * 1e-3;
  };
  const planner::PlannerOptions popt = plannerOptions(s);
  std::vector<std::unique_ptr<planner::Planner>> planners;
  std::vector<std::unique_ptr<planner::RecordingPlanner>> recorders;
  std::vector<sim::SwarmMember> members;
  std::vector<const perception::DronePerception*> sensing;  // owned by the members
  for (const auto& spec : s.agents) {
    sim::SwarmMember m;
    // Perception off: every planner shares the ground truth. On: each plans on its own map.
    const map::OccupancyGrid* inflated = maps.inflated.get();
    const map::DistanceField* field = maps.esdf.get();
    if (s.perception.enabled) {
      auto sensor = std::make_unique<perception::DronePerception>(
          dronePerceptionOptions(s, spec.id), &s.world.obstacles, s.world.bounds,
          s.world.resolution_m, wallSeconds);
      inflated = &sensor->map().inflated();
      field = &sensor->map().esdf();
      sensing.push_back(sensor.get());
      m.sensor = std::move(sensor);
      m.start_yaw_rad = initialYaw(s, spec.id);
      m.heading = headingOptions(s);
    }
    // CHECK: the exact shapes with the ground truth; with perception the drone's own voxel map,
    // with perception.check_allowance_m (default half a voxel) for its overestimate of the
    // distance to a surface inside a hit voxel. A drone that braked inside that band may leave it
    // (optim::relaxedClearance), and one whose map shows its trajectory unsafe too soon for a
    // replan brakes (Agent::onTrajectoryUnsafe).
    planners.push_back(std::make_unique<planner::Planner>(
        popt, inflated, field, fixed ? planner::Clock{} : planner::Clock(wallSeconds)));
    if (!s.perception.enabled) planners.back()->setCheckField(maps.exact.get());
    recorders.push_back(std::make_unique<planner::RecordingPlanner>(
        planners.back().get(), options.plan_requests, nullptr));
    m.agent = std::make_unique<swarm::Agent>(agentOptions(s, spec.id), spec.start, 0.0,
                                             recorders.back().get(), compute);
    m.vehicle.mass_kg = s.vehicle.mass_kg;
    m.vehicle.inertia_kgm2 = s.vehicle.inertia_kgm2;
    m.start = spec.start;
    members.push_back(std::move(m));
  }
  comm::SimNetworkOptions net;
  net.seed = s.network.seed ^ (s.simulation.seed * 0x9E3779B97F4A7C15ULL);
  net.default_link.fixed_delay_s = s.network.delay_ms * 1e-3;
  net.default_link.jitter_s = s.network.jitter_ms * 1e-3;
  net.default_link.jitter_kind =
      s.network.jitter == config::JitterKind::kNone     ? comm::JitterKind::kNone
      : s.network.jitter == config::JitterKind::kNormal ? comm::JitterKind::kNormal
                                                        : comm::JitterKind::kUniform;
  if (s.network.jitter_ms <= 0.0) net.default_link.jitter_kind = comm::JitterKind::kNone;
  net.default_link.loss_probability = s.network.loss_probability;

  sim::SwarmWorldOptions wopt;
  wopt.control_rate_hz = s.simulation.control_rate_hz;
  wopt.log_rate_hz = s.simulation.log_rate_hz;
  wopt.time_limit_s = s.simulation.time_limit_s;
  wopt.metrics.goal_tolerance_m = s.simulation.goal_tolerance_m;
  sim::SwarmWorld world(wopt, net, std::move(members), &s.world.obstacles);

  if (!options.out_dir.empty()) std::filesystem::create_directories(options.out_dir);
  FileRecorder recorder(options.out_dir, options, s.agents.size());
  std::function<void(double)> progress;
  if (options.progress) {
    progress = [](double t) {
      if (std::fmod(t, 5.0) < 1e-6 || std::fmod(t, 5.0) > 5.0 - 1e-6) {
        fmt::print(stderr, "  sim t = {:.0f} s\n", t);
      }
    };
  }
  RunOutcome out;
  out.result = world.run(&recorder, progress);
  out.wall_time_s = wallSeconds() - wall_start;

  std::vector<double> compute_ms;
  nlohmann::json summary = metricsJson(out.result.metrics);
  for (std::size_t i = 0; i < world.members().size(); ++i) {
    const auto& agent = *world.members()[i].agent;
    const auto& st = agent.stats();
    compute_ms.insert(compute_ms.end(), st.compute_ms.begin(), st.compute_ms.end());
    auto& j = summary["agents"][i];
    j["replans"] = st.replans;
    j["plan_failures"] = st.plan_failures;
    j["late_plans"] = st.late_plans;
    j["delay_check_failures"] = st.delay_check_failures;
    j["commits"] = st.commits;
    j["replan_requests"] = st.replan_requests;
    j["emergency_stops"] = st.emergency_stops;
    j["detours"] = st.detours;
    j["mean_peer_trajectories_per_plan"] =
        st.replans > 0 ? static_cast<double>(st.planned_peer_trajectories) / st.replans : 0.0;
    j["messages_rejected"] = agent.peers().rejected();
    j["jerk_integral_m2ps5"] = out.result.jerk_integral_m2ps5[i];
    j["max_tracking_error_m"] = out.result.max_tracking_error_m[i];
    j["last_plan_failure"] = st.last_failure;
    nlohmann::json events = nlohmann::json::array();
    for (const auto& e : st.events) events.push_back({{"t", e.t_s}, {"kind", e.kind}});
    j["events"] = events;
  }
  addRunHeader(summary, s, config::toString(s.simulation.compute_model), compute_ms);
  summary["sim_time_s"] = out.result.sim_time_s;
  summary["wall_time_s"] = out.wall_time_s;
  summary["real_time_factor"] = out.result.sim_time_s / std::max(out.wall_time_s, 1e-9);
  summary["network"] = {{"messages", out.result.network.messages},
                        {"copies_delivered", out.result.network.delivered},
                        {"copies_dropped", out.result.network.dropped},
                        {"max_delay_ms", out.result.network.max_delay_s * 1e3}};
  summary["metrics_rate_hz"] = s.simulation.control_rate_hz;
  summary["perception"] = perceptionSummary(s, sensing, maps.esdf->grid());
  out.summary = summary;

  if (!options.out_dir.empty()) {
    std::ofstream(options.out_dir + "/map.json") << map::toJson(s.world).dump(1) << '\n';
    std::ofstream sj(options.out_dir + "/summary.json");
    sj << summary.dump(2) << '\n';
    if (!sj) throw std::runtime_error(fmt::format("cannot write {}/summary.json", options.out_dir));
    if (options.write_picture) {
      drawFlight(s, recorder.paths, options.out_dir + "/flight.png",
                 fmt::format("{} | mode {} | delay {} ms | seed {} | perception {} | "
                             "collision-free {}",
                             s.name, swarm::toString(s.planner.mode), s.network.delay_ms,
                             s.simulation.seed, s.perception.enabled ? "on" : "off",
                             out.result.metrics.collisionFree() ? "yes" : "NO"));
      // What drone 0 saw: its own map at the end of the run.
      if (!sensing.empty()) {
        drawDroneMap(s, sensing.front()->map(), 0, recorder.paths.front(),
                     options.out_dir + "/perception_map.png");
      }
    }
  }
  return out;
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
