// The world's sections of a scenario (section_readers.h): map, vehicle, agents, network,
// simulation.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/config/section_readers.h"
#include "swarmplan/sim/quadrotor_dynamics.h"

namespace swarmplan::config::sections {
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

}  // namespace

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
  // The simulated vehicle (sim::VehicleParams) has a fixed thrust and moment envelope: the mass
  // must leave it able to hover and to accelerate by a_max in any direction, and the inertia
  // must be one a rigid body can have and the attitude loop can turn within its moment limits.
  const sim::VehicleParams body;
  VehicleSpec v;
  v.radius_m = r.getDouble("radius_m", v.radius_m, 0.01, 5.0);
  v.tracking_bound_m = r.getDouble("tracking_bound_m", v.tracking_bound_m, 0.0, 5.0);
  v.v_max_mps = r.getDouble("v_max_mps", v.v_max_mps, 0.05, 50.0);
  v.a_max_mps2 = r.getDouble("a_max_mps2", v.a_max_mps2, 0.05, 50.0);
  v.mass_kg = r.getDouble("mass_kg", v.mass_kg, kMinMassKg, kMaxMassKg);
  const double thrust_accel = body.max_thrust_n / v.mass_kg - body.gravity_mps2;
  if (v.a_max_mps2 > thrust_accel) {
    r.fail(r.has("a_max_mps2") ? "a_max_mps2" : "mass_kg",
           fmt::format("a_max_mps2 = {} m/s^2 with mass_kg = {} kg needs {:.2f} N of thrust upward, "
                       "the vehicle has {} N (allowed: a_max_mps2 <= max thrust / mass_kg - g = "
                       "{:.2f} m/s^2)",
                       v.a_max_mps2, v.mass_kg, v.mass_kg * (v.a_max_mps2 + body.gravity_mps2),
                       body.max_thrust_n, thrust_accel));
  }
  if (r.has("inertia_kgm2")) {
    v.inertia_kgm2 = r.requireVec3("inertia_kgm2", kMinInertiaKgm2, kMaxInertiaKgm2);
    const Vec3& j = v.inertia_kgm2;
    for (int a = 0; a < 3; ++a) {
      const double other = j[(a + 1) % 3] + j[(a + 2) % 3];
      if (j[a] > other * (1.0 + 1e-9)) {
        r.fail("inertia_kgm2",
               fmt::format("[{}, {}, {}]: entry {} is larger than the sum of the other two, which "
                           "no rigid body has (allowed: each principal moment <= the sum of the "
                           "other two)",
                           j.x(), j.y(), j.z(), a));
      }
    }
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
  constexpr double kMaxOffsetMs = 1e7;  // about 2.8 h
  const YAML::Node offsets = r.node("clock_offset_ms");
  if (offsets.IsSequence()) {
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      const std::string path = fmt::format("{}[{}]", r.keyPath("clock_offset_ms"), i);
      double v = 0.0;
      try {
        if (!offsets[i].IsScalar()) throw YAML::Exception(YAML::Mark(), "");
        v = offsets[i].as<double>();
      } catch (const YAML::Exception&) {
        failAt(r.file(), offsets[i], path, "expected a number of ms");
      }
      if (!(v >= -kMaxOffsetMs && v <= kMaxOffsetMs)) {
        failAt(r.file(), offsets[i], path,
               fmt::format("{} is out of range (allowed: [{}, {}] ms)", v, -kMaxOffsetMs,
                           kMaxOffsetMs));
      }
      s.clock_offsets_ms.push_back(v);
    }
  } else {
    s.clock_offset_bound_ms = r.getOptionalDouble("clock_offset_ms", 0.0, kMaxOffsetMs);
  }
  r.finish();
  return s;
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

}  // namespace swarmplan::config::sections
