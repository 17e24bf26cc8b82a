// Typed scenario: everything a run needs, loaded from one YAML file (configs/scenarios/*.yaml).
// Every section is optional and has documented defaults; see README.md "Scenario files".
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarmplan/comm/link_model.h"
#include "swarmplan/common/enum_names.h"
#include "swarmplan/common/types.h"
#include "swarmplan/frontend/topo_prm.h"
#include "swarmplan/map/forest_generator.h"
#include "swarmplan/map/obstacles.h"
#include "swarmplan/optim/cost_options.h"
#include "swarmplan/perception/depth_camera.h"
#include "swarmplan/perception/fused_map.h"
#include "swarmplan/planner/planner.h"
#include "swarmplan/sim/quadrotor_dynamics.h"
#include "swarmplan/swarm/agent.h"
#include "swarmplan/swarm/delay_check.h"

namespace swarmplan::config {

/// map.generator: the seeded forest.
struct ForestGeneratorSpec {
  std::uint64_t seed = 1;
  map::ForestOptions forest;
};

struct MapSpec {
  map::Bounds bounds;                            ///< map.bounds {min, max}, metres
  double resolution_m = 0.2;                     ///< map.resolution_m, > 0
  std::optional<ForestGeneratorSpec> generator;  ///< map.generator (absent: no random obstacles)
  std::vector<map::Obstacle> obstacles;          ///< map.obstacles: explicit shapes
};

/// vehicle: defaults from the modules that use them (planner radius, cost limits, dynamics).
struct VehicleSpec {
  double radius_m = planner::PlannerOptions{}.radius_m;   ///< body radius: collisions, inflation
  double v_max_mps = optim::CostOptions{}.v_max_mps;      ///< v_max
  double a_max_mps2 = optim::CostOptions{}.a_max_mps2;    ///< a_max
  double mass_kg = sim::VehicleParams{}.mass_kg;          ///< m in eq. (2)
  Vec3 inertia_kgm2 = sim::VehicleParams{}.inertia_kgm2;  ///< diagonal of J in eq. (4)
};

struct AgentSpec {
  int id = 0;
  Vec3 start = Vec3::Zero();
  Vec3 goal = Vec3::Zero();
};

/// network.jitter: the simulated link's jitter distribution (comm/link_model.h).
using JitterKind = comm::JitterKind;

struct NetworkSpec {
  double delay_ms = 0.0;   ///< fixed one-way delay
  double jitter_ms = 0.0;  ///< bound of the random part added to the delay
  JitterKind jitter = JitterKind::kUniform;
  double loss_probability = 0.0;  ///< each delivery dropped with this probability, [0, 1)
  std::uint64_t seed = 7;
  /// Radio range (network.range_m): a message reaches only drones this close to the sender when
  /// sent; unset: every drone. docs/design.md, "10 to 1000 drones", gives the smallest range
  /// that keeps the planning safe.
  std::optional<double> range_m;
};

using swarm::DelayCheckRule;
using swarm::DelayMode;

/// planner: one default per parameter. The module option structs are embedded (the loader reads
/// into them) or a scalar takes its default from the module that uses it; setup/ turns the spec
/// into PlannerOptions and AgentOptions.
struct PlannerSpec {
  DelayMode mode = swarm::DelayCheckOptions{}.mode;
  DelayCheckRule failure_rule = swarm::DelayCheckOptions{}.rule;
  /// danger_set: endpoints (Alg. 2) | swept (swarm/delay_check.h), which peers cdd watches
  swarm::DangerSet danger_set = swarm::DelayCheckOptions{}.danger_set;
  std::optional<double> delta_dc_ms;  ///< δ_DC; default: max network delay + 50 ms
  std::optional<double> t_max_ms;     ///< t_max for x_max = v_max t_max; default: horizon / v_max
  /// Latency-aware δ_DC: adaptive_delta_dc (on), delta_dc_quantile (0.99), delta_dc_margin_ms
  /// (50), delta_dc_max_ms (1000); never below the configured δ_DC.
  swarm::AdaptiveDelayOptions adaptive{.enabled = true};
  /// republish_period_s: the committed trajectory again after this long without one (0: never).
  /// Default 0.5 s: a lost committed message is recovered within 0.5 s plus the latency.
  double republish_period_s = 0.5;
  int max_topo_paths = frontend::TopoPrmOptions{}.max_paths;  ///< K candidates per replan
  /// Optimize shortest first until this many are feasible (0: all).
  int stop_after_feasible = planner::PlannerOptions{}.stop_after_feasible;
  double horizon_m = swarm::AgentOptions{}.horizon_m;  ///< local goal distance towards the goal
  double replan_period_s = swarm::AgentOptions{}.replan_period_s;      ///< between two replans
  double safety_margin_m = planner::PlannerOptions{}.safety_margin_m;  ///< beyond the radii sum
  /// give_way_lane_m, give_way_aside_m, give_way_hold_s (swarm/give_way.h); on when planner.aim
  /// holds give_way.
  swarm::GiveWayOptions give_way;
  /// profile (default | paper): the pipeline and defaults the keys below start from.
  planner::Profile profile = planner::Profile::kDefault;
  /// aim, candidates, solve: the liveness pipeline as ordered lists (planner/pipeline.h).
  planner::Pipeline pipeline = planner::pipelineOf(planner::Profile::kDefault);
  double retime_factor = planner::PlannerOptions{}.retime_factor;  ///< each `slower` step
  /// polish_swarm_margin_m: J_w's margin in the limits polish (0: the solve's swarm_margin_m)
  double polish_swarm_margin_m = optim::OptimizerOptions{}.polish_swarm_margin_m;
  /// smoothness_preconditioner_mu: the back end's L-BFGS on J_s's metric (A + mu I; 0: off, the
  /// paper's plain control points; optim/smoothness_preconditioner.h). Unset: 0.005, but 0 with
  /// perception (setup::plannerOptions: a converged solve sits where J_c balances the other
  /// terms, nearer obstacles than the voxel map's error allows for; measured in the README).
  std::optional<double> smoothness_preconditioner_mu;
  /// optimizer_evaluations: NLopt evaluations per solve (optim::OptimizerOptions::max_evaluations)
  int optimizer_evaluations = optim::OptimizerOptions{}.max_evaluations;
  /// optimizer_relative_tolerance: NLopt ftol_rel of a solve (OptimizerOptions::relative_tolerance)
  double optimizer_relative_tolerance = optim::OptimizerOptions{}.relative_tolerance;
  /// peer_brake (on|off): brake for a peer's executed trajectory that collides too soon for a
  /// replan (with a delay check only; swarm/agent.h)
  bool peer_brake = swarm::AgentOptions{}.peer_brake;
  std::uint64_t seed = 11;  ///< front-end sampling seed
  /// Back end, eq. (5): λ_s, λ_c, λ_d, λ_w, λ_t, J_c's safe distance, J_w's margin and
  /// swarm_relax (on|off, the relaxed J_w thresholds) are read
  /// here; the vehicle fields (v_max, a_max, radius) are set from `vehicle` by setup/.
  optim::CostOptions cost;
  double nominal_speed_fraction = 0.85;  ///< initial timing speed as a fraction of v_max
};

enum class ComputeModel { kFixed, kMeasured };

struct SimulationSpec {
  double time_limit_s = 60.0;
  double goal_tolerance_m = swarm::AgentOptions{}.goal_tolerance_m;  ///< at the goal: this close
  double control_rate_hz = 500.0;                                    ///< RK4 + controller rate
  double log_rate_hz = 100.0;                                        ///< states.csv rate
  ComputeModel compute_model = ComputeModel::kFixed;
  double fixed_compute_ms = 10.0;  ///< charged per plan call under the fixed model
  std::uint64_t seed = 1;
  /// Each drone's first plan waits a seeded uniform delay in [0, start_stagger_s] (RMADER
  /// staggers its circle by 0.25 s): trials of a scene without a forest differ by their seed.
  double start_stagger_s = 0.0;
};

/// perception: every drone senses the forest with its own depth camera and plans in the map it
/// fused (off: every planner shares the ground-truth map). See README.md "Perception".
struct PerceptionSpec {
  bool enabled = false;                   ///< perception.enabled (or `perception: on|off`)
  perception::DepthCameraOptions camera;  ///< perception.camera
  /// perception.fusion; inflation_m is not read (it follows vehicle.radius_m +
  /// planner.safety_margin_m, like the ground-truth map's inflation).
  perception::FusedMapOptions fusion;
  /// Frames rendered at the start before the first plan, at yaws evenly spread over 360 degrees
  /// from the initial heading (1: only the frame along the heading).
  int initial_scan_frames = 4;
  double start_free_radius_m = 0.5;  ///< voxels this close to the start are known free at take-off
  double max_yaw_rate_dps = 120.0;   ///< heading follows the direction of travel at most this fast
  double yaw_lookahead_s = 0.3;  ///< heading of the committed trajectory's velocity this far ahead
  /// Added to the CHECK clearance (radius + planner margin) where the own voxel map is checked
  /// (the planner's CHECK and the sensor's test of the committed trajectory): a voxel-centre
  /// ESDF overestimates the distance to a surface inside an occupied voxel by up to half a voxel
  /// across a face. Default: half of map.resolution_m.
  std::optional<double> check_allowance_m;
  /// Deceleration of the emergency stop when a frame shows the committed trajectory unsafe too
  /// soon for a replan (Agent::onTrajectoryUnsafe).
  double brake_decel_mps2 = swarm::AgentOptions{}.brake_decel_mps2;
};

struct Scenario {
  std::string name;         ///< scenario name (defaults to the file stem)
  std::string source_file;  ///< where it was loaded from
  MapSpec map;
  VehicleSpec vehicle;
  std::vector<AgentSpec> agents;
  NetworkSpec network;
  PlannerSpec planner;
  SimulationSpec simulation;
  PerceptionSpec perception;
  /// The world built from `map` (generator + explicit obstacles), filled by loadScenario.
  map::WorldMap world;
};

std::string toString(ComputeModel model);
std::string toString(JitterKind kind);
std::string toString(perception::UnknownPolicy policy);

}  // namespace swarmplan::config

namespace swarmplan {
template <>
struct EnumNames<config::ComputeModel> {
  static constexpr std::array table{NamedValue{config::ComputeModel::kFixed, "fixed"},
                                    NamedValue{config::ComputeModel::kMeasured, "measured"}};
};
}  // namespace swarmplan
