// swarmplan launch SCENARIO.yaml --out DIR: one `swarmplan agent` process per drone (fork/exec
// of this binary) plus a recorder thread listening on DDS; writes the same run directory as
// `swarmplan sim`. Here: the flags and stages 1-3 (spawn, record, reap); stage 4, the run
// directory, is launch_run.h, the PX4 side (--vehicle px4) launch_px4.h, --recover
// launch_recover.h.
#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "commands.h"
#include "dds_config.h"
#include "launch_netns.h"
#include "launch_px4.h"
#include "launch_recover.h"
#include "launch_run.h"
#include "launch_security.h"
#include "launch_summary.h"
#include "output_dir.h"
#include "swarmplan/common/check.h"
#include "swarmplan/config/input_limits.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/dds/clock.h"
#include "swarmplan/dds/drone_runtime.h"
#include "swarmplan/dds/px4_link.h"
#include "swarmplan/dds/security.h"
#include "swarmplan/dds/swarm_recorder.h"
#include "swarmplan/runtime/child_process.h"
#include "swarmplan/runtime/stop_signal.h"
#include "swarmplan/setup/drone_options.h"

namespace swarmplan::apps {
namespace {

struct LaunchArgs {
  std::string scenario;
  std::string out = "out/launch";
  std::optional<double> timeout_s;
  int domain = 0;
  std::string dds_config;
  std::optional<int> kill_agent;
  double kill_after_s = 5.0;
  double plan_budget_ms = 100.0;
  double linger_s = 1.0;
  std::string mode;
  std::optional<double> delay_ms;
  std::optional<double> jitter_ms;
  std::string security;   ///< credentials directory (swarmplan security init), empty: throwaway
  bool insecure = false;  ///< --insecure: no DDS Security at all
  std::string recover;   ///< --recover DIR: complete a killed launch's run directory
  bool quiet = false;
  std::string vehicle = "simulated";  ///< simulated | px4 (docs/px4.md)
  std::string hosts = "local";        ///< local | netns (docs/multi-host.md)
  std::string px4_kit;
  std::vector<std::string> px4_params;  ///< NAME=VALUE for every PX4 instance
  double px4_tracking_bound_m = 0.6;
};

constexpr double kGraceS = 5.0;  // after SIGTERM, before SIGKILL

std::string num(double v) { return fmt::format("{}", v); }

/// The scenario with the command's overrides, checked for the DDS runtime, and what the
/// launch derives from the arguments.
struct LaunchSetup {
  config::Scenario scenario;
  std::string dds_config;  ///< resolved XML file, empty: Cyclone's default
  double timeout_s = 0.0;
  std::string px4_kit;  ///< --vehicle px4: the kit found
  int px4_domain = 0;   ///< --vehicle px4: the DDS domain of PX4's bridges (dds::defaultPx4Domain)
  LaunchSecurity security;  ///< off with --insecure; the default's are made in runLaunch
};

LaunchSetup prepareLaunch(const LaunchArgs& a) {
  LaunchSetup l;
  l.scenario = config::loadScenario(a.scenario);
  applyLaunchOverrides(l.scenario, a.mode, a.delay_ms, a.jitter_ms);
  dds::requireDdsSupport(l.scenario);
  const int n = static_cast<int>(l.scenario.agents.size());
  if (a.kill_agent && *a.kill_agent >= n) {
    throw UsageError(
        fmt::format("--kill-agent {}: {} has drones 0..{}", *a.kill_agent, a.scenario, n - 1));
  }
  l.dds_config = resolveDdsConfig(a.dds_config);
  l.timeout_s = a.timeout_s.value_or(l.scenario.simulation.time_limit_s + 20.0);
  if (a.hosts == "netns") checkNetnsLaunch(a.vehicle, a.dds_config, n);
  if (a.vehicle == "px4") {
    l.px4_kit = px4LaunchKit(a.px4_kit, n);
    l.px4_domain = dds::defaultPx4Domain(a.domain, !a.insecure);
    if (!a.timeout_s) l.timeout_s += kPx4StartupS;
  }
  // Every drone's and the recorder's credentials, before anything is written or started.
  if (!a.security.empty()) {
    checkLaunchCredentials(a.security, n, a.domain);
    l.security = {true, a.security, false, 0.0};  // as given; the agents get it absolute
  }
  return l;
}

// --- Stage 1: spawnAgents ---

/// The `swarmplan agent` command line of drone i; with namespace hosts its host's Cyclone
/// configuration and security directory.
std::vector<std::string> agentArgs(const LaunchArgs& a, const LaunchSetup& l, double epoch, int i,
                                   const NetnsHosts* hosts) {
  std::vector<std::string> args = {"agent",
                                   std::filesystem::absolute(a.scenario).string(),
                                   "--id",
                                   std::to_string(i),
                                   "--domain",
                                   std::to_string(a.domain),
                                   "--epoch-s",
                                   fmt::format("{:.6f}", epoch),
                                   "--timeout-s",
                                   num(l.timeout_s),
                                   "--linger-s",
                                   num(a.linger_s),
                                   "--plan-budget-ms",
                                   num(a.plan_budget_ms),
                                   "--out",
                                   fmt::format("{}/agents/agent_{}.json", a.out, i),
                                   "--parent-pid",
                                   std::to_string(::getpid())};
  const std::string dds_config = hosts ? hosts->drone(i).dds_config : l.dds_config;
  if (!dds_config.empty()) args.insert(args.end(), {"--dds-config", dds_config});
  if (!a.mode.empty()) args.insert(args.end(), {"--mode", a.mode});
  if (a.delay_ms) args.insert(args.end(), {"--delay-ms", num(*a.delay_ms)});
  if (a.jitter_ms) args.insert(args.end(), {"--jitter-ms", num(*a.jitter_ms)});
  // The scenario's network.clock_offset_ms, injected into each drone's time base as on a host
  // whose clock is off (the recorder takes them back out: it records the truth).
  if (const double off_s = setup::clockOffsetsS(l.scenario)[static_cast<std::size_t>(i)];
      off_s != 0.0) {
    args.insert(args.end(), {"--clock-offset-ms", fmt::format("{:.6f}", off_s * 1e3)});
  }
  if (l.security.enabled) {
    args.insert(args.end(),
                {"--security", hosts ? hosts->drone(i).security
                                     : std::filesystem::absolute(l.security.credentials).string()});
  } else {
    args.emplace_back("--insecure");
  }
  if (const auto cap = config::inputLimits().max_bytes; cap != config::InputLimits{}.max_bytes) {
    args.insert(args.end(), {"--max-input-mb", num(static_cast<double>(cap) / (1 << 20))});
  }
  if (a.vehicle == "px4") {
    const std::vector<std::string> px4 = px4AgentArgs(i, a.px4_tracking_bound_m, l.px4_domain);
    args.insert(args.end(), px4.begin(), px4.end());
  }
  return args;
}

/// One `swarmplan agent` process per drone, its log in agents/agent_I.log. Called before this
/// process creates any DDS entity (a child would inherit its sockets); each agent gets SIGTERM
/// when the launcher dies (PR_SET_PDEATHSIG), so it ends its run cleanly instead of flying on.
/// With namespace hosts each agent is started in its drone's namespace (setns before exec), as
/// its host's agent.sh says.
std::vector<runtime::ChildProcess> spawnAgents(const LaunchArgs& a, const LaunchSetup& l,
                                               double epoch, const NetnsHosts* hosts) {
  const std::string exe = runtime::selfExecutable();
  std::vector<runtime::ChildProcess> children;
  for (int i = 0; i < static_cast<int>(l.scenario.agents.size()); ++i) {
    const std::vector<std::string> args = agentArgs(a, l, epoch, i, hosts);
    if (hosts) hosts->writeAgentCommand(i, exe, args);
    children.emplace_back(exe, args, fmt::format("{}/agents/agent_{}.log", a.out, i), SIGTERM, "",
                          std::vector<std::string>{}, hosts ? hosts->drone(i).netns : "");
  }
  return children;
}

// --- Stage 2: record ---

/// Fault injection: SIGKILLs --kill-agent once --kill-after-s passed.
/// With PX4 the time counts from when every drone flies (PX4 start-up takes 20-35 s).
void injectKill(const LaunchArgs& a, std::vector<runtime::ChildProcess>& children, double now,
                FlightRecord& r, const dds::Px4Recorder* px4) {
  const double since = px4 ? px4->allFlyingSinceS() : 0.0;
  if (!a.kill_agent || since < 0.0 || now - since < a.kill_after_s) return;
  const auto victim = static_cast<std::size_t>(*a.kill_agent);
  if (r.killed[victim] || !children[victim].running()) return;
  children[victim].signal(SIGKILL);
  r.killed[victim] = true;
  if (!a.quiet) fmt::print("  t = {:.1f} s: killed agent {} (fault injection)\n", now, victim);
}

/// Supervises the drones until every process ended (SIGTERM on a signal or timeout, SIGKILL
/// kGraceS later), while the recorder takes their states and trajectories; then stops it.
FlightRecord record(const LaunchArgs& a, double timeout_s,
                    std::vector<runtime::ChildProcess>& children, dds::SwarmRecorder& recorder,
                    const std::function<double()>& clock, const dds::Px4Recorder* px4) {
  FlightRecord r;
  r.killed.assign(children.size(), false);
  double kill_all_at = -1.0;  // SIGKILL what still runs then (after SIGTERM)
  double next_progress = 5.0;
  for (;;) {
    const double now = clock();
    int running = 0;
    for (auto& c : children) running += c.poll() ? 0 : 1;
    if (running == 0) break;
    injectKill(a, children, now, r, px4);
    if (r.stopped_by.empty() && (runtime::stopRequested() || now > timeout_s + 2.0)) {
      r.stopped_by = runtime::stopRequested() ? fmt::format("signal {}", runtime::stopSignal())
                                              : std::string("timeout");
      if (!a.quiet) fmt::print("  {}: stopping the drones (SIGTERM)\n", r.stopped_by);
      for (auto& c : children) c.signal(SIGTERM);
      kill_all_at = now + (a.vehicle == "px4" ? kPx4LandingS : kGraceS);
    }
    if (kill_all_at >= 0.0 && now > kill_all_at) {
      for (auto& c : children) c.signal(SIGKILL);
      kill_all_at = -1.0;
    }
    if (!a.quiet && now >= next_progress) {
      fmt::print("  t = {:.0f} s: {} of {} drones flying\n", now, running, children.size());
      next_progress += 5.0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the last states in flight
  recorder.stop();
  r.wall_time_s = clock();
  return r;
}

// --- Stage 3: reapAgents ---

/// Each drone's process exit and counters (agents/agent_I.json). A drone whose process died
/// mid-flight (its stream ended without `done`) is taken to fly its last committed trajectory,
/// as the others assume (see StateResampler). Prints the drones that failed.
std::vector<AgentProcessReport> reapAgents(const std::string& out,
                                           const std::vector<runtime::ChildProcess>& children,
                                           const FlightRecord& r,
                                           const dds::RecorderCounts& counts) {
  std::vector<AgentProcessReport> reports;
  for (int i = 0; i < static_cast<int>(children.size()); ++i) {
    AgentProcessReport rep;
    rep.id = i;
    rep.exit = children[static_cast<std::size_t>(i)].exit();
    rep.killed_by_launcher = r.killed[static_cast<std::size_t>(i)];
    const auto st = counts.last_status.find(i);
    const bool finished =
        st != counts.last_status.end() && st->second == dds::DroneStateMsg::Status::kDone;
    rep.continued_on_committed =
        !finished && counts.last_committed.contains(i) && rep.exit && rep.exit->term_signal != 0;
    std::ifstream in(fmt::format("{}/agents/agent_{}.json", out, i));
    if (in) {
      try {
        rep.counters = nlohmann::json::parse(in);
      } catch (const nlohmann::json::exception&) {
        rep.counters = nullptr;
      }
    }
    if (!rep.killed_by_launcher && (!rep.exit || rep.exit->exit_code != 0)) {
      fmt::print(stderr, "agent {} failed: {} (see {}/agents/agent_{}.log)\n", i,
                 rep.exit ? rep.exit->describe() : "not reaped", out, i);
    }
    reports.push_back(std::move(rep));
  }
  return reports;
}

int runLaunch(const LaunchArgs& a) {
  if (!a.recover.empty()) return recoverLaunch(a.recover, a.vehicle == "px4", a.quiet);
  if (a.scenario.empty()) throw UsageError("launch: a scenario file (or --recover DIR) is required");
  LaunchSetup l = prepareLaunch(a);
  const config::Scenario& s = l.scenario;
  const int n = static_cast<int>(s.agents.size());
  makeOutputDir(a.out);
  makeOutputDir(a.out + "/agents");
  runtime::installStopHandlers();
  if (!a.quiet) {
    fmt::print(
        "launch: {} ({} drones), mode {}, delay {} ms, DDS domain {}, timeout {} s, security {}\n",
        s.name, n, swarm::toString(s.delay_check.check.mode), s.network.delay_ms, a.domain,
        l.timeout_s,
        a.insecure ? std::string("OFF (--insecure: anyone on the domain can hear the swarm and "
                                 "publish as any drone)")
        : l.security.enabled ? "on (" + l.security.credentials + ")"
                             : std::string("on"));
    std::fflush(stdout);
  }
  if (!a.insecure && a.security.empty()) {
    l.security = makeLaunchCredentials(a.out, n, a.domain, a.quiet);
  }
  // Namespace hosts: made before anything is started, removed last (also when this throws
  // later, or a signal stops the flight).
  std::optional<NetnsHosts> hosts;
  if (a.hosts == "netns") hosts.emplace(a.out, n, l.security, a.domain, a.quiet);

  const double epoch = dds::wallClockS();
  writeLaunchManifest(a.out, {std::filesystem::absolute(a.scenario).string(),
                              config::readInputFile(a.scenario, "scenario"), a.mode, a.delay_ms,
                              a.jitter_ms, a.domain, epoch, l.timeout_s, l.security,
                              hosts ? hosts->toJson() : localHostsJson()});
  const std::function<double()> clock = [epoch] { return dds::wallClockS() - epoch; };
  // The agents first, then the recorder's participant: a child forked after a DDS entity exists
  // would share its sockets. The agents load the scenario, build their maps and wait for each
  // other (--wait-peers-s) before flying, so the recorder is listening long before they move.
  std::optional<LaunchPx4> px4;  // the XRCE agent and one PX4 per drone
  if (!l.px4_kit.empty()) {
    px4.emplace(l.px4_kit, a.out, n, a.domain, l.px4_domain, a.px4_params, a.quiet);
  }
  // Each agent tells its participant in agents/agent_I.json.participant; the recorder pins the
  // drone's id to it, so a second process claiming the id is not recorded (dds/writer_claims.h).
  std::vector<std::string> participant_files;
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    participant_files.push_back(fmt::format("{}/agents/agent_{}.json.participant", a.out, i));
    std::filesystem::remove(participant_files.back());  // a stale one from an earlier run
  }
  std::vector<runtime::ChildProcess> children = spawnAgents(a, l, epoch, hosts ? &*hosts : nullptr);
  std::vector<Vec3> starts;
  for (const auto& spec : s.agents) starts.push_back(spec.start);
  dds::ParticipantOptions popt;
  popt.domain_id = a.domain;
  popt.config = hosts ? hosts->recorder().dds_config : l.dds_config;
  if (l.security.enabled) {
    popt.security = {hosts ? hosts->recorder().security : l.security.credentials,
                     dds::kRecorderIdentity};
  }
  // On its own host, the recorder's participant is made in the recorder's namespace: its
  // sockets and Cyclone's threads stay there, this thread goes back.
  std::optional<runtime::ScopedNetns> in_recorder_host;
  if (hosts) in_recorder_host.emplace(hosts->recorder().netns);
  dds::SwarmRecorder recorder(popt, starts, a.out + "/trajectories.jsonl", clock,
                              setup::messageCheckOptions(s),  // roster and plausibility
                              a.out + "/" + kRecordingLog);
  in_recorder_host.reset();
  recorder.pinParticipantsFrom(std::move(participant_files));
  recorder.trueClockOffsets(setup::clockOffsetsS(s));
  recorder.start();
  if (px4) px4->listen(recorder, starts, clock, l.dds_config);
  const FlightRecord r =
      record(a, l.timeout_s, children, recorder, clock, px4 ? px4->recorder() : nullptr);
  if (px4) px4->stop(kGraceS);
  const std::vector<AgentProcessReport> reports = reapAgents(a.out, children, r, recorder.counts());
  RecordedFlight flight = recordedFlight(recorder);
  if (px4) flight.states = px4->states(reports);  // PX4's odometry
  const std::vector<runtime::ChildProcess> none;
  const nlohmann::json j = writeLaunchRun(
      {a.out, a.domain, a.vehicle == "px4", a.quiet, l.security,
       hosts ? hosts->toJson() : localHostsJson()},
      s, r, flight, reports, [&] { recorder.commitTrajectories(); }, "",
      px4 ? px4->processes() : none);
  if (runtime::stopRequested()) return 128 + runtime::stopSignal();  // the shell convention
  return launchExit(j);
}

}  // namespace

Command addLaunchCommand(CLI::App& app) {
  auto a = std::make_shared<LaunchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "launch",
      "Fly a scenario's swarm in real time with one 'swarmplan agent' process per drone over "
      "Cyclone DDS, recording the flight. Writes the same DIR/summary.json, states.csv, "
      "trajectories.jsonl, map.json and flight.png as 'swarmplan sim' (plus agents/: each "
      "drone's counters and log). Secured by default: DDS Security with throwaway credentials "
      "made in DIR/security/ (--security CREDS: your own, --insecure: none), every drone's checked "
      "before anything starts. Ctrl-C stops every drone and still writes what was recorded; a "
      "killed launcher leaves DIR/recording.log for --recover. Exit status: 0 every drone at its "
      "goal, 1 a drone short of its goal or a process that died, 2 bad input (also credentials "
      "refused), 128+N stopped by signal N");
  cmd->add_option("scenario", a->scenario, "Scenario YAML file");
  cmd->add_option("--recover", a->recover,
                  "Complete the run directory DIR of a launch that was killed before it finished, "
                  "from DIR/launch.json, DIR/recording.log and the agents' JSON (summary.json "
                  "says partial: true and why); flies nothing");
  cmd->add_option("--out", a->out, "Output directory")->capture_default_str();
  cmd->add_option("--timeout-s", a->timeout_s,
                  "Wall seconds before the drones are stopped (default: time_limit_s + 20)")
      ->check(FiniteRange(0.1, 36000.0));
  cmd->add_option("--domain", a->domain, "DDS domain id")
      ->check(FiniteRange(0, 230))
      ->capture_default_str();
  cmd->add_option("--dds-config", a->dds_config,
                  "Cyclone DDS XML file; default: $CYCLONEDDS_URI if set, else "
                  "configs/dds/loopback.xml");
  cmd->add_option("--kill-agent", a->kill_agent,
                  "Fault injection: SIGKILL this drone's process after --kill-after-s")
      ->check(FiniteRange(0, 100000));
  cmd->add_option("--kill-after-s", a->kill_after_s,
                  "When to kill --kill-agent (wall s from the launch; with --vehicle px4 from "
                  "when every drone flies)")
      ->check(FiniteRange(0.0, 36000.0))
      ->capture_default_str();
  cmd->add_option("--plan-budget-ms", a->plan_budget_ms,
                  "Planning time each drone reserves ahead of its replanning point")
      ->check(FiniteRange(1.0, 5000.0))
      ->capture_default_str();
  cmd->add_option("--linger-s", a->linger_s, "Drones stay this long at their goal")
      ->check(FiniteRange(0.0, 600.0))
      ->capture_default_str();
  cmd->add_option("--mode", a->mode, "Delay handling: none, all, cdd (default: the scenario's)")
      ->check(CLI::IsMember(enumNames<swarm::DelayMode>()));
  cmd->add_option("--delay-ms", a->delay_ms, "Injected one-way delay (ms)")
      ->check(FiniteRange(0.0, 10000.0));
  cmd->add_option("--jitter-ms", a->jitter_ms, "Injected jitter bound (ms)")
      ->check(FiniteRange(0.0, 10000.0));
  CLI::Option* security =
      cmd->add_option("--security", a->security,
                      "DDS Security with the credentials in this directory ('swarmplan security "
                      "init'): every drone flies as identity drone_<id>, the recorder as "
                      "'recorder'; each one's credentials are checked before anything starts. "
                      "Default: throwaway credentials made in OUT/security/");
  cmd->add_flag("--insecure", a->insecure,
                "Fly without DDS Security: anyone on the DDS domain can hear the swarm and "
                "publish as any drone")
      ->excludes(security);
  cmd->add_flag("--quiet", a->quiet, "Only print errors");
  cmd->add_option("--vehicle", a->vehicle,
                  "simulated, or px4: one PX4 SITL instance (SIH) per drone and the Micro "
                  "XRCE-DDS Agent from the PX4 kit, each agent flying its PX4 offboard; states.csv "
                  "from PX4's odometry (docs/px4.md). Secured, PX4's bridges (which have no DDS "
                  "Security) are on DDS domain --domain + 1, the swarm's topics stay secured")
      ->check(CLI::IsMember({"simulated", "px4"}))
      ->capture_default_str();
  cmd->add_option("--hosts", a->hosts,
                  "local: every process on this host over loopback; netns: every drone and the "
                  "recorder on a host of its own, a network namespace joined to the others by a "
                  "veth pair and a bridge (needs root), set up as docs/multi-host.md sets up real "
                  "machines: per host OUT/hosts/NAME/ with its Cyclone configuration, its own "
                  "security files and its agent command")
      ->check(CLI::IsMember({"local", "netns"}))
      ->capture_default_str();
  cmd->add_option("--px4-kit", a->px4_kit,
                  "PX4 SITL kit directory (default: $SWARMPLAN_PX4_KIT, else ../shared/px4-sitl)");
  cmd->add_option("--px4-param", a->px4_params,
                  "NAME=VALUE: a PX4 parameter for every instance (repeatable)");
  cmd->add_option("--px4-tracking-bound-m", a->px4_tracking_bound_m,
                  "Tracking error each drone's radius is widened by (swarmplan agent)")
      ->check(FiniteRange(0.0, 5.0))
      ->capture_default_str();
  return [cmd, a]() {
    if (!cmd->parsed()) return -1;
    return runLaunch(*a);
  };
}

}  // namespace swarmplan::apps
