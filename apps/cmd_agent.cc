// swarmplan agent SCENARIO.yaml --id I: one drone of the scenario as its own process, in real
// time over Cyclone DDS (dds/drone_runtime.h).
#include <fmt/format.h>

#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "dds_config.h"
#include "swarmplan/common/atomic_file.h"
#include "swarmplan/common/check.h"
#include "swarmplan/common/version.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/dds/drone_runtime.h"
#include "swarmplan/dds/px4_link.h"
#include "swarmplan/dds/security.h"
#include "swarmplan/dds/security_check.h"
#include "swarmplan/run/overrides.h"
#include "swarmplan/runtime/stop_signal.h"

namespace swarmplan::apps {
namespace {

struct AgentArgs {
  std::string scenario;
  int id = -1;
  int domain = 0;
  std::string dds_config;
  std::optional<double> timeout_s;
  double linger_s = 1.0;
  double epoch_s = 0.0;
  double clock_offset_ms = 0.0;  ///< this drone's clock reads true time plus this
  double plan_budget_ms = 100.0;
  double state_rate_hz = 100.0;
  double peer_timeout_s = 1.0;
  double wait_peers_s = 3.0;
  std::string mode;
  std::optional<double> delay_ms;
  std::optional<double> jitter_ms;
  std::string out;
  std::optional<int> parent_pid;
  std::string security;   ///< credentials directory (swarmplan security init)
  bool insecure = false;  ///< --insecure: explicitly without DDS Security
  bool quiet = false;
  std::string vehicle = "simulated";  ///< simulated | px4
  int px4_instance = 0;
  std::optional<int> px4_domain;  ///< default: dds::defaultPx4Domain
  std::string px4_namespace;
  double px4_tracking_bound_m = 0.6;
  double px4_setpoint_rate_hz = 50.0;
  double px4_hold_margin_m = 0.5;
  double px4_connect_timeout_s = 60.0;
  double px4_setpoint_lead_s = 0.0;
};

/// Flies drone a.id of the scenario (dds::runDrone) and prints / writes its counters.
int runAgent(const AgentArgs& a) {
  // First of all: a stop (SIGINT/SIGTERM, or the launcher's death) that arrives while the
  // scenario loads still ends the run through its normal path, with the counters written.
  runtime::installStopHandlers();
  if (a.parent_pid && !runtime::stopWhenParentDies(*a.parent_pid)) {
    fmt::print(stderr, "agent {}: launcher (pid {}) is gone: stopping\n", a.id, *a.parent_pid);
  }
  if (a.security.empty() && !a.insecure) {
    throw UsageError(
        "agent: give --security DIR (fly secured with the credentials of 'swarmplan security "
        "init') or --insecure (fly without DDS Security: anyone on the domain can hear the swarm "
        "and publish as any drone)");
  }
  config::Scenario s = config::loadScenario(a.scenario);
  run::RunOverrides ov;
  if (!a.mode.empty()) ov.mode = run::parseDelayMode(a.mode);
  ov.delay_ms = a.delay_ms;
  ov.jitter_ms = a.jitter_ms;
  run::applyOverrides(s, ov);
  dds::requireDdsSupport(s);
  if (a.id >= static_cast<int>(s.agents.size())) {
    throw UsageError(
        fmt::format("--id {}: {} has drones 0..{}", a.id, a.scenario, s.agents.size() - 1));
  }
  if (!a.security.empty()) {  // what the plugins would refuse, said before anything starts
    dds::requireValidCredentials(
        a.security, {dds::droneIdentity(a.id)}, a.domain,
        fmt::format("agent --security {}: credentials refused:", a.security));
  }
  dds::DroneRuntimeOptions o;
  o.id = a.id;
  o.participant.domain_id = a.domain;
  o.participant.config = resolveDdsConfig(a.dds_config);
  if (!a.security.empty()) o.participant.security = {a.security, dds::droneIdentity(a.id)};
  // A clock that reads X ms ahead: every stamp it writes and every time it reads is X ms later.
  o.epoch_s = a.epoch_s - a.clock_offset_ms * 1e-3;
  o.clock_offset_ms = a.clock_offset_ms;
  o.timeout_s = a.timeout_s.value_or(s.simulation.time_limit_s + 10.0);
  o.linger_s = a.linger_s;
  o.plan_budget_s = a.plan_budget_ms * 1e-3;
  o.state_rate_hz = std::min(a.state_rate_hz, s.simulation.control_rate_hz);
  o.peer_timeout_s = a.peer_timeout_s;
  o.wait_peers_s = a.wait_peers_s;
  o.verbose = !a.quiet;
  if (a.vehicle == "px4") {
    dds::Px4ControlSpec px4;
    px4.instance = a.px4_instance;
    px4.domain = a.px4_domain.value_or(dds::defaultPx4Domain(a.domain, !a.security.empty()));
    if (!a.security.empty() && px4.domain == a.domain) {
      throw UsageError(fmt::format(
          "--px4-domain {0} with --security: PX4's bridge has no DDS Security and Cyclone DDS "
          "cannot hold secured and unsecured participants in one domain; give PX4 another "
          "domain (its UXRCE_DDS_DOM_ID; default: --domain + 1), or fly --insecure",
          px4.domain));
    }
    px4.ns = a.px4_namespace;
    px4.tracking_bound_m = a.px4_tracking_bound_m;
    px4.setpoint_rate_hz = a.px4_setpoint_rate_hz;
    px4.setpoint_lead_s = a.px4_setpoint_lead_s;
    px4.sequence.connect_timeout_s = a.px4_connect_timeout_s;
    o.px4 = px4;
    o.px4_hold_margin_m = a.px4_hold_margin_m;
  }
  if (!a.out.empty()) o.participant_file = a.out + ".participant";
  nlohmann::json j = dds::runDrone(s, o);
  j["scenario"] = s.name;
  j["scenario_file"] = s.source_file;
  j["runtime"] = "dds";
  j["domain"] = a.domain;
  j["git_commit"] = gitCommit();
  if (!a.out.empty()) writeFileAtomically(a.out, j.dump(2) + "\n");
  if (!a.quiet) fmt::print("{}\n", j.dump(2));
  if (j.value("exit_reason", "") == "vehicle_failed") {
    fmt::print(stderr, "agent {}: {}\n", a.id, j["vehicle_error"].get<std::string>());
  }
  // Short of the goal is no success: timeout, blocked, a failed vehicle and a stop each have
  // their own code (runtime/drone_outcome.h).
  return j["exit_code"].get<int>();
}

}  // namespace

Command addAgentCommand(CLI::App& app) {
  auto a = std::make_shared<AgentArgs>();
  CLI::App* cmd = app.add_subcommand(
      "agent",
      "Fly ONE drone of a scenario in real time as its own process: the simulated vehicle "
      "(SE(3) controller + quadrotor dynamics) at the control rate, planning on its own thread, "
      "trajectories and states over Cyclone DDS (topics rt/swarmplan/*). Start one per drone "
      "(in any order, on one or several hosts), or use 'swarmplan launch'. Ends at the goal (after "
      "a linger), on timeout or on SIGINT/SIGTERM, and prints its counters as JSON. Exit status: 0 "
      "at its goal, 3 timeout, 4 blocked, 6 a peer's clock off beyond agent.clock_offset_limit_ms, "
      "128+N stopped by signal N, 1 error, 2 bad input (also: no --security/--insecure, bad keys)");
  cmd->add_option("scenario", a->scenario, "Scenario YAML file")->required();
  cmd->add_option("--id", a->id, "Drone id: index into the scenario's agents")
      ->required()
      ->check(FiniteRange(0, 100000));
  cmd->add_option("--domain", a->domain, "DDS domain id (every drone of a swarm uses the same)")
      ->check(FiniteRange(0, 230))
      ->capture_default_str();
  cmd->add_option("--dds-config", a->dds_config,
                  "Cyclone DDS XML file (or file:// URI); default: $CYCLONEDDS_URI if set, else "
                  "configs/dds/loopback.xml (one host). configs/dds/multi_host.xml: several hosts");
  cmd->add_option("--timeout-s", a->timeout_s,
                  "Give up after this many wall seconds (default: simulation.time_limit_s + 10)")
      ->check(FiniteRange(0.1, 36000.0));
  cmd->add_option("--linger-s", a->linger_s,
                  "Stay this long at the goal so the others still see this drone")
      ->check(FiniteRange(0.0, 600.0))
      ->capture_default_str();
  cmd->add_option("--clock-offset-ms", a->clock_offset_ms,
                  "Shift this drone's time base by X ms (positive: its clock runs ahead), as a "
                  "clock that disagrees with its peers' would (the simulator's "
                  "network.clock_offset_ms; docs/design.md section 4, \"Clocks that disagree\")")
      ->check(FiniteRange(-1e7, 1e7))
      ->capture_default_str();
  cmd->add_option("--epoch-s", a->epoch_s,
                  "Time origin (wall-clock seconds since 1970) shared by every drone of a run; "
                  "0: plain wall clock")
      ->check(FiniteRange(0.0, 1e11))
      ->capture_default_str();
  cmd->add_option("--plan-budget-ms", a->plan_budget_ms,
                  "Planning time reserved ahead of the replanning point A")
      ->check(FiniteRange(1.0, 5000.0))
      ->capture_default_str();
  cmd->add_option("--state-rate-hz", a->state_rate_hz, "DroneState publication rate")
      ->check(FiniteRange(20.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--peer-timeout-s", a->peer_timeout_s,
                  "State silence after which a peer counts as lost")
      ->check(FiniteRange(0.05, 600.0))
      ->capture_default_str();
  cmd->add_option("--wait-peers-s", a->wait_peers_s,
                  "Wait at most this long to hear every other drone before flying")
      ->check(FiniteRange(0.0, 600.0))
      ->capture_default_str();
  cmd->add_option("--mode", a->mode, "Delay handling: none, all, cdd (default: the scenario's)")
      ->check(CLI::IsMember(enumNames<swarm::DelayMode>()));
  cmd->add_option("--delay-ms", a->delay_ms, "Injected one-way delay (ms), default: the scenario's")
      ->check(FiniteRange(0.0, 10000.0));
  cmd->add_option("--jitter-ms", a->jitter_ms, "Injected jitter bound (ms)")
      ->check(FiniteRange(0.0, 10000.0));
  cmd->add_option("--out", a->out, "Also write the counters (JSON) to this file");
  cmd->add_option("--parent-pid", a->parent_pid,
                  "Supervisor's pid ('swarmplan launch' passes its own): when it dies the drone "
                  "stops (SIGTERM via PR_SET_PDEATHSIG) and writes what it has")
      ->check(FiniteRange(1, 4194304));
  CLI::Option* security = cmd->add_option(
      "--security", a->security,
      "DDS Security: fly as identity drone_<id> with the credentials in this directory "
      "('swarmplan security init'; checked before anything starts); unauthenticated participants "
      "are not heard and messages of another identity claiming a drone's id are rejected. With "
      "--vehicle px4 only the link to PX4 is unsecured (its own participant on --px4-domain). "
      "This or --insecure is required");
  cmd->add_flag("--insecure", a->insecure,
                "Fly without DDS Security: anyone on the DDS domain can hear the swarm and "
                "publish as any drone")
      ->excludes(security);
  cmd->add_flag("--quiet", a->quiet, "No progress lines on stderr");
  cmd->add_option("--vehicle", a->vehicle,
                  "simulated: the SE(3) controller + quadrotor model in this process; px4: a PX4 "
                  "autopilot over its uXRCE-DDS bridge, offboard (docs/px4.md). A PX4 failure "
                  "(not found, arming or mode refused, odometry lost, failsafe) exits 5")
      ->check(CLI::IsMember({"simulated", "px4"}))
      ->capture_default_str();
  cmd->add_option("--px4-instance", a->px4_instance,
                  "PX4 instance: topics rt/px4_N/fmu/... (rt/fmu/... for 0), MAV_SYS_ID N + 1")
      ->check(FiniteRange(0, 254))
      ->capture_default_str();
  cmd->add_option("--px4-domain", a->px4_domain,
                  "DDS domain of PX4's uXRCE-DDS bridge (PX4's UXRCE_DDS_DOM_ID). Default: "
                  "--domain with --insecure; with --security --domain + 1 (229 for 230), the "
                  "link to PX4 being the one unsecured part (PX4's bridge has no DDS Security)")
      ->check(FiniteRange(0, 230));
  cmd->add_option("--px4-namespace", a->px4_namespace,
                  "PX4's topic namespace (its PX4_UXRCE_DDS_NS) instead of the instance's");
  cmd->add_option("--px4-tracking-bound-m", a->px4_tracking_bound_m,
                  "Tracking error the safety margin allows: added to the drone's radius; a larger "
                  "error brakes the drone and tells its peers")
      ->check(FiniteRange(0.0, 5.0))
      ->capture_default_str();
  cmd->add_option("--px4-setpoint-rate-hz", a->px4_setpoint_rate_hz,
                  "offboard_control_mode + trajectory_setpoint rate")
      ->check(FiniteRange(50.0, 250.0))
      ->capture_default_str();
  cmd->add_option("--px4-setpoint-lead-s", a->px4_setpoint_lead_s,
                  "Send the committed trajectory this far ahead of now (PX4's tracking lag)")
      ->check(FiniteRange(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--px4-hold-margin-m", a->px4_hold_margin_m,
                  "Added to the radius of a lost PX4 peer held where it was last heard")
      ->check(FiniteRange(0.0, 5.0))
      ->capture_default_str();
  cmd->add_option("--px4-connect-timeout-s", a->px4_connect_timeout_s,
                  "PX4 not found when no odometry arrived by then")
      ->check(FiniteRange(1.0, 600.0))
      ->capture_default_str();
  return [cmd, a]() {
    if (!cmd->parsed()) return -1;
    return runAgent(*a);
  };
}

}  // namespace swarmplan::apps
