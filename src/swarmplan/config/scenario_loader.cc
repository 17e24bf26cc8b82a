#include "swarmplan/config/scenario_loader.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "swarmplan/common/safe_path.h"
#include "swarmplan/config/param_reader.h"
#include "swarmplan/config/yaml_reader.h"
#include "swarmplan/map/forest_generator.h"

namespace swarmplan::config {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxAgents = 1000;
/// Every coordinate of the map (bounds, shapes) lies within +-100 km: a sane range that keeps
/// every extent, distance and voxel index finite.
constexpr double kCoordLimitM = 1e5;

map::Obstacle readObstacle(const YAML::Node& n, const std::string& file, const std::string& path) {
  YamlReader r(n, file, path);
  const std::string type = r.getChoice("type", "", {"box", "cylinder"});
  if (type == "box") {
    map::Box b;
    b.min = r.requireVec3("min", -kCoordLimitM, kCoordLimitM);
    b.max = r.requireVec3("max", -kCoordLimitM, kCoordLimitM);
    if (!((b.max.array() > b.min.array()).all())) {
      r.fail("max", "must be greater than min on every axis");
    }
    r.finish();
    return b;
  }
  map::Cylinder c;
  c.center = r.requireVec2("center");
  if (c.center.cwiseAbs().maxCoeff() > kCoordLimitM) {
    r.fail("center", fmt::format("[{}, {}] is out of range (allowed: every entry in [{}, {}])",
                                 c.center.x(), c.center.y(), -kCoordLimitM, kCoordLimitM));
  }
  c.radius_m = r.requireDouble("radius_m", 1e-3, kCoordLimitM);
  c.z_min_m = r.requireDouble("z_min_m", -kCoordLimitM, kCoordLimitM);
  c.z_max_m = r.requireDouble("z_max_m", -kCoordLimitM, kCoordLimitM);
  if (c.z_max_m <= c.z_min_m) r.fail("z_max_m", "must be greater than z_min_m");
  r.finish();
  return c;
}

MapSpec readMap(YamlReader r) {
  MapSpec m;
  if (r.has("bounds")) {
    YamlReader b = r.child("bounds");
    m.bounds.min = b.requireVec3("min", -kCoordLimitM, kCoordLimitM);
    m.bounds.max = b.requireVec3("max", -kCoordLimitM, kCoordLimitM);
    if (!((m.bounds.max.array() > m.bounds.min.array()).all())) {
      b.fail("max", "must be greater than min on every axis");
    }
    b.finish();
  } else {
    (void)r.child("bounds");
    m.bounds.min = Vec3(-20, -15, 0);
    m.bounds.max = Vec3(20, 15, 2);
  }
  m.resolution_m = r.getDouble("resolution_m", 0.2, 0.01, 5.0);
  if (r.has("generator")) {
    YamlReader g = r.child("generator");
    (void)g.getChoice("type", "forest", {"forest"});
    ForestGeneratorSpec spec;
    spec.seed = g.getSeed("seed", 1);
    auto& f = spec.forest;
    f.num_boxes = g.getInt("num_boxes", f.num_boxes, 0, 100000);
    f.num_cylinders = g.getInt("num_cylinders", f.num_cylinders, 0, 100000);
    f.box_side_min_m = g.getDouble("box_side_min_m", f.box_side_min_m, 0.01, 100);
    f.box_side_max_m = g.getDouble("box_side_max_m", f.box_side_max_m, 0.01, 100);
    f.cylinder_radius_min_m =
        g.getDouble("cylinder_radius_min_m", f.cylinder_radius_min_m, 0.01, 50);
    f.cylinder_radius_max_m =
        g.getDouble("cylinder_radius_max_m", f.cylinder_radius_max_m, 0.01, 50);
    f.clear_radius_m = g.getDouble("clear_radius_m", f.clear_radius_m, 0.0, 100);
    f.min_gap_m = g.getDouble("min_gap_m", f.min_gap_m, 0.0, 100);
    f.max_attempts_per_obstacle =
        g.getInt("max_attempts_per_obstacle", f.max_attempts_per_obstacle, 1, 10000000);
    if (f.box_side_max_m < f.box_side_min_m) g.fail("box_side_max_m", "must be >= box_side_min_m");
    if (f.cylinder_radius_max_m < f.cylinder_radius_min_m) {
      g.fail("cylinder_radius_max_m", "must be >= cylinder_radius_min_m");
    }
    g.finish();
    m.generator = spec;
  } else {
    (void)r.child("generator");
  }
  const YAML::Node obs = r.node("obstacles");
  if (obs.IsDefined() && !obs.IsNull()) {
    if (!obs.IsSequence())
      failAt(r.file(), obs, r.keyPath("obstacles"), "expected a list of shapes");
    for (std::size_t i = 0; i < obs.size(); ++i) {
      m.obstacles.push_back(
          readObstacle(obs[i], r.file(), fmt::format("{}[{}]", r.keyPath("obstacles"), i)));
    }
  }
  r.finish();
  return m;
}

VehicleSpec readVehicle(YamlReader r) {
  VehicleSpec v;
  v.radius_m = r.getDouble("radius_m", v.radius_m, 0.01, 5.0);
  v.v_max_mps = r.getDouble("v_max_mps", v.v_max_mps, 0.05, 50.0);
  v.a_max_mps2 = r.getDouble("a_max_mps2", v.a_max_mps2, 0.05, 50.0);
  v.mass_kg = r.getDouble("mass_kg", v.mass_kg, 0.01, 100.0);
  if (r.has("inertia_kgm2")) {
    v.inertia_kgm2 = r.requireVec3("inertia_kgm2");
    if ((v.inertia_kgm2.array() <= 0.0).any()) r.fail("inertia_kgm2", "every entry must be > 0");
  } else {
    (void)r.node("inertia_kgm2");
  }
  r.finish();
  return v;
}

std::vector<AgentSpec> readAgents(const YAML::Node& n, const std::string& file) {
  std::vector<AgentSpec> agents;
  if (!n.IsDefined() || n.IsNull()) return agents;
  if (n.IsSequence()) {
    if (n.size() > static_cast<std::size_t>(kMaxAgents)) {
      failAt(file, n, "agents",
             fmt::format("{} agents (allowed: at most {})", n.size(), kMaxAgents));
    }
    for (std::size_t i = 0; i < n.size(); ++i) {
      YamlReader a(n[i], file, fmt::format("agents[{}]", i));
      AgentSpec spec;
      spec.id = static_cast<int>(i);
      spec.start = a.requireVec3("start");
      spec.goal = a.requireVec3("goal");
      a.finish();
      agents.push_back(spec);
    }
    return agents;
  }
  YamlReader r(n, file, "agents");
  YamlReader c = r.child("circle");
  if (!r.has("circle"))
    r.fail("circle", "expected a list of {start, goal} or a 'circle' formation");
  const int count = c.getInt("count", 10, 1, kMaxAgents);
  const double radius = c.requireDouble("radius_m", 0.1, 1e4);
  const double z = c.getDouble("z_m", 1.0, -kInf, kInf);
  const Vec2 center = c.has("center") ? c.requireVec2("center") : Vec2::Zero();
  if (!c.has("center")) (void)c.node("center");
  c.finish();
  r.finish();
  for (int i = 0; i < count; ++i) {
    const double a = 2.0 * std::numbers::pi * i / count;
    AgentSpec spec;
    spec.id = i;
    spec.start = Vec3(center.x() + radius * std::cos(a), center.y() + radius * std::sin(a), z);
    spec.goal = Vec3(center.x() - radius * std::cos(a), center.y() - radius * std::sin(a), z);
    agents.push_back(spec);
  }
  return agents;
}

NetworkSpec readNetwork(YamlReader r) {
  NetworkSpec s;
  s.delay_ms = r.getDouble("delay_ms", s.delay_ms, 0.0, 10000.0);
  s.jitter_ms = r.getDouble("jitter_ms", s.jitter_ms, 0.0, 10000.0);
  s.jitter = r.getEnum("jitter", s.jitter);
  s.loss_probability = r.getDouble("loss_probability", s.loss_probability, 0.0, 0.99);
  s.seed = r.getSeed("seed", s.seed);
  s.range_m = r.getOptionalDouble("range_m", 0.1, 1e7);
  r.finish();
  return s;
}

/// on | off (also true | false, which YAML spells the same way).
bool readSwitch(YamlReader& r, const std::string& key, bool fallback) {
  const std::string v = r.getChoice(key, fallback ? "on" : "off", {"on", "off", "true", "false"});
  return v == "on" || v == "true";
}

/// Keys of the planner section that the liveness pipeline replaced, and what to write instead.
constexpr std::array<std::pair<const char*, const char*>, 10> kRemovedPlannerKeys{{
    {"guide", "remove 'guide' from planner.aim to turn it off"},
    {"give_way", "remove 'give_way' from planner.aim to turn it off"},
    {"yield_rest_points", "remove 'yield_rest_points' from planner.aim to turn it off"},
    {"pin_final_goal", "remove 'pin_goal' from planner.aim to turn it off"},
    {"lazy_front_end", "remove 'straight' from planner.candidates to turn it off"},
    {"keep_committed_way", "remove 'committed_way' from planner.candidates to turn it off"},
    {"peer_detours", "remove 'peer_detours' from planner.candidates to turn it off"},
    {"waiting_plans", "remove 'waiting' from planner.candidates to turn it off"},
    {"limits_retry", "off is planner.solve with 'slower_if_infeasible' in place of each 'slower'"},
    {"precondition_on_retry",
     "off is planner.solve: [smooth, slower, slower] (every solve in J_s's metric)"},
}};

/// Keys that moved from the planner section to the section of the module they configure.
constexpr std::array<std::pair<const char*, const char*>, 27> kMovedPlannerKeys{{
    {"mode", "delay_check.mode"},
    {"failure_rule", "delay_check.failure_rule"},
    {"danger_set", "delay_check.danger_set"},
    {"delta_dc_ms", "delay_check.delta_dc_ms"},
    {"t_max_ms", "delay_check.t_max_ms"},
    {"adaptive_delta_dc", "delay_check.adaptive"},
    {"delta_dc_quantile", "delay_check.adaptive_quantile"},
    {"delta_dc_margin_ms", "delay_check.adaptive_margin_ms"},
    {"delta_dc_max_ms", "delay_check.adaptive_max_ms"},
    {"republish_period_s", "agent.republish_period_s"},
    {"horizon_m", "agent.horizon_m"},
    {"replan_period_s", "agent.replan_period_s"},
    {"give_way_lane_m", "agent.give_way_lane_m"},
    {"give_way_aside_m", "agent.give_way_aside_m"},
    {"give_way_hold_s", "agent.give_way_hold_s"},
    {"peer_brake", "agent.peer_brake"},
    {"polish_swarm_margin_m", "optimizer.polish_swarm_margin_m"},
    {"smoothness_preconditioner_mu", "optimizer.smoothness_preconditioner_mu"},
    {"optimizer_evaluations", "optimizer.max_evaluations"},
    {"optimizer_relative_tolerance", "optimizer.relative_tolerance"},
    {"lambda_smooth", "optimizer.lambda_smooth"},
    {"lambda_obstacle", "optimizer.lambda_obstacle"},
    {"lambda_feasibility", "optimizer.lambda_feasibility"},
    {"lambda_swarm", "optimizer.lambda_swarm"},
    {"lambda_terminal", "optimizer.lambda_terminal"},
    {"obstacle_safe_distance_m", "optimizer.obstacle_safe_distance_m"},
    {"swarm_relax", "optimizer.swarm_relax"},
}};

/// The defaults a profile gives before the planner, optimizer and agent sections are read.
void applyProfile(Scenario& s) {
  s.planner.pipeline = planner::pipelineOf(s.profile);
  if (s.profile == planner::Profile::kPaper) {
    s.planner.stop_after_feasible = 0;  // every candidate optimized, the lowest cost wins
    s.planner.optimizer.cost.swarm_relax = false;  // J_w's constant C
    s.agent.peer_brake = false;                    // the paper has no brake for peers
  }
}

void readPlanner(YamlReader r, Scenario& s) {
  for (const auto& [key, instead] : kRemovedPlannerKeys) {
    if (r.has(key)) {
      r.fail(key, fmt::format("this switch was replaced by the liveness pipeline: {} "
                              "(docs/parameters.md)",
                              instead));
    }
  }
  for (const auto& [key, moved] : kMovedPlannerKeys) {
    if (r.has(key)) {
      r.fail(key, fmt::format("moved to {} (sections follow the modules: agent, delay_check, "
                              "planner, optimizer; docs/parameters.md)",
                              moved));
    }
  }
  s.profile = r.getEnum("profile", s.profile);
  applyProfile(s);
  s.planner_seed = r.getSeed("seed", s.planner_seed);
  readTable(r, planner::plannerParams(), s.planner);
  if (const std::string e = planner::pipelineError(s.planner.pipeline); !e.empty()) {
    r.fail(e.substr(0, e.find(':')), e.substr(e.find(':') + 2));
  }
  r.finish();
}

/// Reads a section whose every key is a row of `table`.
template <typename T>
void readSection(YamlReader r, const ParamTable<T>& table, T& out) {
  readTable(r, table, out);
  r.finish();
}

SimulationSpec readSimulation(YamlReader r) {
  SimulationSpec s;
  s.time_limit_s = r.getDouble("time_limit_s", s.time_limit_s, 0.1, 36000.0);
  s.goal_tolerance_m = r.getDouble("goal_tolerance_m", s.goal_tolerance_m, 0.01, 10.0);
  s.control_rate_hz = r.getDouble("control_rate_hz", s.control_rate_hz, 100.0, 10000.0);
  s.log_rate_hz = r.getDouble("log_rate_hz", s.log_rate_hz, 1.0, 1000.0);
  s.compute_model = r.getEnum("compute_model", s.compute_model);
  s.fixed_compute_ms = r.getDouble("fixed_compute_ms", s.fixed_compute_ms, 0.0, 10000.0);
  s.seed = r.getSeed("seed", s.seed);
  s.start_stagger_s = r.getDouble("start_stagger_s", s.start_stagger_s, 0.0, 60.0);
  r.finish();
  return s;
}

perception::DepthCameraOptions readCamera(YamlReader r) {
  perception::DepthCameraOptions c;
  c.width_px = r.getInt("width_px", c.width_px, 4, 4096);
  c.height_px = r.getInt("height_px", c.height_px, 4, 4096);
  c.horizontal_fov_deg = r.getDouble("fov_deg", c.horizontal_fov_deg, 1.0, 170.0);
  c.max_range_m = r.getDouble("range_m", c.max_range_m, 0.5, 100.0);
  c.rate_hz = r.getDouble("rate_hz", c.rate_hz, 0.5, 200.0);
  c.noise_stddev_m = r.getDouble("noise_stddev_m", c.noise_stddev_m, 0.0, 1.0);
  c.noise_stddev_per_m = r.getDouble("noise_stddev_per_m", c.noise_stddev_per_m, 0.0, 0.5);
  r.finish();
  return c;
}

perception::FusedMapOptions readFusion(YamlReader r) {
  perception::FusedMapOptions f;
  f.hit_log_odds = r.getDouble("hit_log_odds", f.hit_log_odds, 0.01, 10.0);
  f.miss_log_odds = r.getDouble("miss_log_odds", f.miss_log_odds, -10.0, -0.01);
  f.min_log_odds = r.getDouble("min_log_odds", f.min_log_odds, -50.0, -0.01);
  f.max_log_odds = r.getDouble("max_log_odds", f.max_log_odds, 0.01, 50.0);
  f.occupied_threshold_log_odds =
      r.getDouble("occupied_threshold_log_odds", f.occupied_threshold_log_odds, 0.01, 50.0);
  if (f.occupied_threshold_log_odds > f.max_log_odds) {
    r.fail("occupied_threshold_log_odds",
           fmt::format("{} is above max_log_odds = {} (allowed: (0, max_log_odds])",
                       f.occupied_threshold_log_odds, f.max_log_odds));
  }
  if (f.min_log_odds > f.miss_log_odds) {
    r.fail("min_log_odds", fmt::format("{} is above miss_log_odds = {} (allowed: <= miss_log_odds)",
                                       f.min_log_odds, f.miss_log_odds));
  }
  if (f.max_log_odds < f.hit_log_odds) {
    r.fail("max_log_odds", fmt::format("{} is below hit_log_odds = {} (allowed: >= hit_log_odds)",
                                       f.max_log_odds, f.hit_log_odds));
  }
  f.hit_overrides_free = readSwitch(r, "hit_overrides_free", f.hit_overrides_free);
  f.occupied_clear_radius_m =
      r.getDouble("occupied_clear_radius_m", f.occupied_clear_radius_m, 0.0, 10.0);
  f.unknown_policy = r.getEnum("unknown", f.unknown_policy);
  f.pixel_stride = r.getInt("pixel_stride", f.pixel_stride, 1, 64);
  f.esdf_margin_m = r.getDouble("esdf_margin_m", f.esdf_margin_m, 0.0, 20.0);
  f.occluded_layer = readSwitch(r, "occluded_layer", f.occluded_layer);
  r.finish();
  return f;
}

/// `perception: on|off`, or the mapping {enabled, camera, fusion, ...}.
PerceptionSpec readPerception(YamlReader& root) {
  PerceptionSpec p;
  const YAML::Node n = root.node("perception");
  if (!n.IsDefined() || n.IsNull()) return p;
  if (n.IsScalar()) {
    const std::string v = n.Scalar();
    if (v != "on" && v != "off" && v != "true" && v != "false") {
      failAt(
          root.file(), n, "perception",
          fmt::format("'{}' is not allowed (allowed: on, off, or a mapping with enabled, "
                      "camera, fusion, initial_scan_frames, start_free_radius_m, max_yaw_rate_dps, "
                      "yaw_lookahead_s, check_allowance_m, brake_decel_mps2)",
                      v));
    }
    p.enabled = v == "on" || v == "true";
    return p;
  }
  YamlReader r(n, root.file(), "perception");
  p.enabled = readSwitch(r, "enabled", true);
  p.camera = readCamera(r.child("camera"));
  p.fusion = readFusion(r.child("fusion"));
  p.initial_scan_frames = r.getInt("initial_scan_frames", p.initial_scan_frames, 1, 36);
  p.start_free_radius_m = r.getDouble("start_free_radius_m", p.start_free_radius_m, 0.0, 5.0);
  p.max_yaw_rate_dps = r.getDouble("max_yaw_rate_dps", p.max_yaw_rate_dps, 5.0, 2000.0);
  p.yaw_lookahead_s = r.getDouble("yaw_lookahead_s", p.yaw_lookahead_s, 0.0, 5.0);
  p.check_allowance_m = r.getOptionalDouble("check_allowance_m", 0.0, 1.0);
  p.brake_decel_mps2 = r.getDouble("brake_decel_mps2", p.brake_decel_mps2, 0.5, 30.0);
  r.finish();
  return p;
}

double voxelCount(const map::Bounds& bounds, double resolution_m) {
  double count = 1.0;
  for (int a = 0; a < 3; ++a) count *= std::ceil((bounds.max[a] - bounds.min[a]) / resolution_m);
  return count;
}

/// Refuses maps whose grids would not fit in kMapMemoryCapBytes, before anything is allocated.
void checkMapMemory(const Scenario& s, const YAML::Node& root) {
  const double bytes = mapMemoryBytes(s.map, s.perception.enabled, s.agents.size());
  if (bytes <= kMapMemoryCapBytes) return;
  const Vec3 e = s.map.bounds.size();
  const double gib = 1024.0 * 1024.0 * 1024.0;
  YamlReader(root["map"], s.source_file, "map")
      .fail(
          "resolution_m",
          fmt::format("{} m over the bounds {} x {} x {} m is {:.0f} voxels: the maps would take "
                      "about {:.1f} GiB ({} bytes per voxel{}) (allowed: at most {:.0f} GiB; use "
                      "a coarser map.resolution_m or smaller map.bounds)",
                      s.map.resolution_m, e.x(), e.y(), e.z(),
                      voxelCount(s.map.bounds, s.map.resolution_m), bytes / gib, kMapBytesPerVoxel,
                      s.perception.enabled
                          ? fmt::format(" + {} per drone with perception", kFusedBytesPerVoxel)
                          : "",
                      kMapMemoryCapBytes / gib));
}

}  // namespace

const ParamTable<DelayCheckSpec>& delayCheckSpecParams() {
  static const ParamTable<DelayCheckSpec> t = [] {
    using D = DelayCheckSpec;
    ParamTable<D> p;
    p.include(swarm::delayCheckParams(), &D::check);
    p.optionalNumber("delta_dc_ms", &D::delta_dc_ms, 0, 10000, "ms",
                     "δ_DC, the window after publishing `new`; unset: the largest network delay "
                     "(+ jitter) + 50 ms");
    p.optionalNumber("t_max_ms", &D::t_max_ms, 0, 10000, "ms",
                     "t_max of Alg. 2 (x_max = v_max t_max); unset: agent.horizon_m / v_max");
    p.include(swarm::adaptiveDelayParams(), &D::adaptive);
    return p;
  }();
  return t;
}

double mapMemoryBytes(const MapSpec& map, bool perception, std::size_t agents) {
  const double per_voxel =
      kMapBytesPerVoxel + (perception ? kFusedBytesPerVoxel * static_cast<double>(agents) : 0.0);
  return voxelCount(map.bounds, map.resolution_m) * per_voxel;
}

void requirePerceptionMapMemory(const Scenario& s) {
  const double bytes = mapMemoryBytes(s.map, true, s.agents.size());
  if (bytes <= kMapMemoryCapBytes) return;
  const double gib = 1024.0 * 1024.0 * 1024.0;
  throw ConfigError(fmt::format(
      "{}: map.resolution_m: with perception on, the maps of {} drones would take about "
      "{:.1f} GiB (allowed: at most {:.0f} GiB; use a coarser map.resolution_m or fly it with "
      "perception off)",
      s.source_file, s.agents.size(), bytes / gib, kMapMemoryCapBytes / gib));
}

map::WorldMap buildWorld(const Scenario& s) {
  map::WorldMap world;
  world.bounds = s.map.bounds;
  world.resolution_m = s.map.resolution_m;
  if (s.map.generator) {
    std::vector<Vec3> clear;
    for (const auto& a : s.agents) {
      clear.push_back(a.start);
      clear.push_back(a.goal);
    }
    try {
      world.obstacles =
          map::generateForest(s.map.bounds, s.map.generator->forest, clear, s.map.generator->seed);
    } catch (const std::exception& e) {
      throw ConfigError(fmt::format("{}: map.generator: {}", s.source_file, e.what()));
    }
  }
  world.obstacles.insert(world.obstacles.end(), s.map.obstacles.begin(), s.map.obstacles.end());
  return world;
}

std::string toString(JitterKind kind) { return std::string(enumName(kind)); }
std::string toString(ComputeModel model) { return std::string(enumName(model)); }
std::string toString(perception::UnknownPolicy policy) { return std::string(enumName(policy)); }

void validateScenario(const Scenario& s) {
  const std::string& f = s.source_file;
  if (s.agents.empty())
    throw ConfigError(fmt::format("{}: agents: at least one agent is required", f));
  const double r = s.vehicle.radius_m;
  for (const auto& a : s.agents) {
    for (const auto& [what, p] : {std::pair{"start", a.start}, std::pair{"goal", a.goal}}) {
      const std::string key = fmt::format("agents[{}].{}", a.id, what);
      if (!s.world.bounds.contains(p)) {
        throw ConfigError(
            fmt::format("{}: {}: [{}, {}, {}] is outside the map bounds [{}, {}, {}]..[{}, {}, {}]",
                        f, key, p.x(), p.y(), p.z(), s.world.bounds.min.x(), s.world.bounds.min.y(),
                        s.world.bounds.min.z(), s.world.bounds.max.x(), s.world.bounds.max.y(),
                        s.world.bounds.max.z()));
      }
      const double d = map::signedDistance(s.world.obstacles, p);
      if (d < r) {
        throw ConfigError(fmt::format(
            "{}: {}: [{}, {}, {}] is inside an obstacle or closer to one than the drone radius "
            "(clearance {:.3f} m, allowed: >= vehicle.radius_m = {} m)",
            f, key, p.x(), p.y(), p.z(), d, r));
      }
    }
  }
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    for (std::size_t j = i + 1; j < s.agents.size(); ++j) {
      const double d = (s.agents[i].start - s.agents[j].start).norm();
      if (d < 2.0 * r) {
        throw ConfigError(fmt::format(
            "{}: agents[{}].start and agents[{}].start are {:.3f} m apart (allowed: >= 2 x "
            "vehicle.radius_m = {} m)",
            f, i, j, d, 2.0 * r));
      }
      const double g = (s.agents[i].goal - s.agents[j].goal).norm();
      if (g < 2.0 * r) {
        throw ConfigError(fmt::format(
            "{}: agents[{}].goal and agents[{}].goal are {:.3f} m apart (allowed: >= 2 x "
            "vehicle.radius_m = {} m)",
            f, i, j, g, 2.0 * r));
      }
    }
  }
}

Scenario parseScenarioSettings(const std::string& yaml_text, const std::string& source) {
  if (!isValidUtf8(source)) {
    throw ConfigError(
        fmt::format("{}: the file name is not valid UTF-8 (allowed: UTF-8 paths)", source));
  }
  const YAML::Node root = loadYamlDocument(yaml_text, source);
  YamlReader r(root, source, "");
  Scenario s;
  s.source_file = source;
  s.name = r.getString("name", std::filesystem::path(source).stem().string());
  if (s.name.empty() || s.name.size() > kMaxNameBytes) {
    r.fail("name", fmt::format("'{}' has {} bytes (allowed: 1 to {} bytes of UTF-8 text)", s.name,
                               s.name.size(), kMaxNameBytes));
  }
  s.map = readMap(r.child("map"));
  s.vehicle = readVehicle(r.child("vehicle"));
  s.agents = readAgents(r.node("agents"), source);
  s.network = readNetwork(r.child("network"));
  readPlanner(r.child("planner"), s);
  readSection(r.child("optimizer"), optim::optimizerParams(), s.planner.optimizer);
  readSection(r.child("agent"), swarm::agentParams(), s.agent);
  readSection(r.child("delay_check"), delayCheckSpecParams(), s.delay_check);
  s.simulation = readSimulation(r.child("simulation"));
  s.perception = readPerception(r);
  if (root.IsMap()) {
    const YAML::Node opt = root["optimizer"];
    s.preconditioner_given =
        opt.IsDefined() && opt.IsMap() && opt["smoothness_preconditioner_mu"].IsDefined();
  }
  if (s.perception.camera.rate_hz > s.simulation.control_rate_hz) {
    throw ConfigError(fmt::format(
        "{}: perception.camera.rate_hz: {} Hz is above simulation.control_rate_hz = {} Hz "
        "(allowed: <= the control rate)",
        source, s.perception.camera.rate_hz, s.simulation.control_rate_hz));
  }
  r.finish();
  checkMapMemory(s, root);
  return s;
}

Scenario parseScenario(const std::string& yaml_text, const std::string& source) {
  Scenario s = parseScenarioSettings(yaml_text, source);
  s.world = buildWorld(s);
  validateScenario(s);
  return s;
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("{}: cannot open the scenario file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScenario(ss.str(), path);
}

}  // namespace swarmplan::config
