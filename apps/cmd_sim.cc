// swarmplan sim SCENARIO.yaml [--mode none|all|cdd] [--delay-ms X] [--seed S]
//                [--perception on|off] [--threads N] --out DIR
#include <fmt/format.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "output_dir.h"
#include "swarmplan/config/parameters.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/run/overrides.h"
#include "swarmplan/run/scenario_run.h"

namespace swarmplan::apps {
namespace {

struct SimArgs {
  std::string scenario;
  std::string out = "out/sim";
  std::string mode;
  std::optional<double> delay_ms;
  std::optional<double> jitter_ms;
  std::optional<std::uint64_t> seed;
  std::optional<std::uint64_t> map_seed;
  std::string compute;
  std::optional<double> time_limit_s;
  std::string perception;
  int threads = 0;
  bool no_states = false;
  bool quiet = false;
  std::vector<std::string> settings;  // --set section.key=value
};

/// The run's headline figures on stdout.
void printSimResult(const std::string& out, const nlohmann::json& j) {
  fmt::print("  collision-free {}  obstacle-collision-free {}  all reached goal {}\n",
             j["collision_free"].get<bool>(), j["obstacle_collision_free"].get<bool>(),
             j["all_reached_goal"].get<bool>());
  fmt::print("  min inter-drone distance {:.3f} m  mean travel time {:.2f} s  mean stops {:.2f}\n",
             j["min_inter_agent_distance_m"].is_null()
                 ? -1.0
                 : j["min_inter_agent_distance_m"].get<double>(),
             j["mean_travel_time_s"].get<double>(), j["mean_stops"].get<double>());
  fmt::print(
      "  replan compute median {:.2f} ms p99 {:.2f} ms  simulated {:.1f} s in {:.1f} s wall "
      "({:.1f}x real time, {} threads)\n",
      j["compute_ms"]["median"].get<double>(), j["compute_ms"]["p99"].get<double>(),
      j["sim_time_s"].get<double>(), j["wall_time_s"].get<double>(),
      j["real_time_factor"].get<double>(), j["threads"].get<int>());
  const auto& p = j["perception"];
  if (p["enabled"].get<bool>()) {
    fmt::print(
        "  perception: {} frames, frame (render + fuse + ESDF) median {:.2f} ms p99 {:.2f} "
        "ms CPU\n",
        p["frames"].get<long>(), p["frame_ms"]["median"].get<double>(),
        p["frame_ms"]["p99"].get<double>());
    fmt::print("  wrote {}/perception_map.png\n", out);
  }
  fmt::print(
      "  wrote {0}/summary.json {0}/states.csv {0}/trajectories.jsonl {0}/map.json "
      "{0}/flight.png\n",
      out);
}

/// Applies the flags to the scenario, runs it (run::runSimulation) and prints the result.
int runSim(const SimArgs& a) {
  config::Scenario s = config::loadScenario(a.scenario);
  run::RunOverrides o;
  if (!a.mode.empty()) o.mode = run::parseDelayMode(a.mode);
  o.delay_ms = a.delay_ms;
  o.jitter_ms = a.jitter_ms;
  o.seed = a.seed;
  o.map_seed = a.map_seed;
  if (!a.compute.empty()) o.compute = run::parseComputeModel(a.compute);
  o.time_limit_s = a.time_limit_s;
  if (!a.perception.empty()) o.perception = run::parseOnOff(a.perception, "--perception");
  run::applyOverrides(s, o);
  for (const std::string& setting : a.settings) config::applySetting(s, setting);
  makeOutputDir(a.out);
  run::RunOptions ro;
  ro.out_dir = a.out;
  ro.write_states = !a.no_states;
  ro.progress = !a.quiet;
  ro.threads = a.threads;
  if (!a.quiet) {
    fmt::print("sim: {} ({} drones), mode {}, delay {} ms, seed {}, compute {}, perception {}\n",
               s.name, s.agents.size(), swarm::toString(s.delay_check.check.mode),
               s.network.delay_ms, s.simulation.seed, config::toString(s.simulation.compute_model),
               s.perception.enabled ? "on" : "off");
  }
  const run::RunOutcome r = run::runSimulation(s, ro);
  if (!a.quiet) printSimResult(a.out, r.summary);
  return 0;
}

}  // namespace

Command addSimCommand(CLI::App& app) {
  auto a = std::make_shared<SimArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sim",
      "Fly a scenario's swarm in simulation: every drone plans alone (Topo-PRM + B-spline "
      "optimization), broadcasts over a simulated network with delay, and is flown by an SE(3) "
      "controller on quadrotor dynamics. Writes DIR/summary.json, states.csv, "
      "trajectories.jsonl, map.json and flight.png");
  cmd->add_option("scenario", a->scenario, "Scenario YAML file")->required();
  cmd->add_option("--out", a->out, "Output directory")->capture_default_str();
  cmd->add_option("--mode", a->mode,
                  "Delay handling: none (EGO-Swarm-like), all (RMADER-like), cdd (the paper); "
                  "default: the scenario's delay_check.check.mode")
      ->check(CLI::IsMember(enumNames<swarm::DelayMode>()));
  cmd->add_option("--delay-ms", a->delay_ms, "Fixed one-way network delay (ms)")
      ->check(FiniteRange(0.0, 10000.0));
  cmd->add_option("--jitter-ms", a->jitter_ms, "Network jitter bound (ms)")
      ->check(FiniteRange(0.0, 10000.0));
  cmd->add_option("--seed", a->seed, "Simulation seed (network and planner streams)")
      ->check(SeedDigits());
  cmd->add_option("--map-seed", a->map_seed, "Forest generator seed (default: the scenario's)")
      ->check(SeedDigits());
  cmd->add_option("--compute", a->compute,
                  "Planning time charged to simulated time: fixed (deterministic) or measured "
                  "(CPU time of each plan call, on the thread that planned it)")
      ->check(CLI::IsMember(enumNames<config::ComputeModel>()));
  cmd->add_option("--time-limit-s", a->time_limit_s, "Simulated time limit (s)")
      ->check(FiniteRange(0.1, 36000.0));
  cmd->add_option("--perception", a->perception,
                  "on: every drone senses the forest with its own depth camera and plans in the "
                  "map it fused; off: all planners share the ground-truth map; default: the "
                  "scenario's perception section")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--threads", a->threads,
                  "Threads that fly the drones: drones that plan at the same simulated instant "
                  "plan in parallel, results applied in drone order (default: the number of "
                  "cores). Outputs do not depend on it except the timing fields (with compute: "
                  "fixed, states.csv, trajectories.jsonl and summary.json are identical for any "
                  "N, but for wall_time_s, real_time_factor, threads and the perception frame "
                  "times)")
      ->check(FiniteRange(1, 1024));
  cmd->add_option("--set", a->settings,
                  "Set a scenario parameter for this run: section.key=value (repeatable; the "
                  "keys are in docs/parameters.md, e.g. planner.candidates=[topo,waiting])");
  cmd->add_flag("--no-states", a->no_states, "Do not write states.csv");
  cmd->add_flag("--quiet", a->quiet, "Only print errors");
  return [cmd, a]() {
    if (!cmd->parsed()) return -1;
    return runSim(*a);
  };
}

}  // namespace swarmplan::apps
