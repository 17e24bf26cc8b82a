// swarmplan launch SCENARIO.yaml --out DIR: one `swarmplan agent` process per drone (fork/exec
// of this binary) plus a recorder thread listening on DDS; writes the same run directory as
// `swarmplan sim`.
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
#include "launch_recover.h"
#include "launch_summary.h"
#include "output_dir.h"
#include "px4_sitl.h"
#include "swarmplan/analysis/states_csv.h"
#include "swarmplan/common/atomic_file.h"
#include "swarmplan/common/check.h"
#include "swarmplan/config/input_limits.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/dds/clock.h"
#include "swarmplan/dds/drone_runtime.h"
#include "swarmplan/dds/px4_recorder.h"
#include "swarmplan/dds/security.h"
#include "swarmplan/dds/swarm_recorder.h"
#include "swarmplan/map/map_json.h"
#include "swarmplan/run/flight_picture.h"
#include "swarmplan/run/overrides.h"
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
  std::string security;  ///< credentials directory (swarmplan security init), empty: off
  std::string recover;   ///< --recover DIR: complete a killed launch's run directory
  bool quiet = false;
  std::string vehicle = "simulated";  ///< simulated | px4 (docs/px4.md)
  std::string px4_kit;
  std::vector<std::string> px4_params;  ///< NAME=VALUE for every PX4 instance
  double px4_tracking_bound_m = 0.6;
};

constexpr double kPx4StartupS = 90.0;
constexpr double kPx4LandingS = 60.0;  // after SIGTERM an agent lands its PX4 first  // PX4 start,
                                       // EKF alignment, arming, climb (docs/px4.md)

constexpr double kGraceS = 5.0;  // after SIGTERM, before SIGKILL

std::string num(double v) { return fmt::format("{}", v); }

/// The scenario with the command's overrides, checked for the DDS runtime, and what the
/// launch derives from the arguments.
struct LaunchSetup {
  config::Scenario scenario;
  std::string dds_config;  ///< resolved XML file, empty: Cyclone's default
  double timeout_s = 0.0;
  std::string px4_kit;  ///< --vehicle px4: the kit found
};

/// The command's overrides applied to `s`.
void applyLaunchOverrides(config::Scenario& s, const std::string& mode,
                          std::optional<double> delay_ms, std::optional<double> jitter_ms) {
  run::RunOverrides ov;
  if (!mode.empty()) ov.mode = run::parseDelayMode(mode);
  ov.delay_ms = delay_ms;
  ov.jitter_ms = jitter_ms;
  run::applyOverrides(s, ov);
}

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
  if (!a.security.empty()) {  // every identity's files, before any process starts
    for (int i = 0; i < n; ++i) (void)dds::securityProperties(a.security, dds::droneIdentity(i));
    (void)dds::securityProperties(a.security, dds::kRecorderIdentity);
  }
  l.timeout_s = a.timeout_s.value_or(l.scenario.simulation.time_limit_s + 20.0);
  if (a.vehicle == "px4") {
    if (!a.security.empty())
      throw UsageError("--security with --vehicle px4: PX4's bridge is not secured");
    if (n > 64) throw UsageError(fmt::format("--vehicle px4: {} drones, at most 64", n));
    l.px4_kit = findPx4Kit(a.px4_kit);  // before anything starts: no kit, a clear message
    if (!a.timeout_s) l.timeout_s += kPx4StartupS;
  }
  return l;
}

// --- Stage 1: spawnAgents ---

/// The `swarmplan agent` command line of drone i.
std::vector<std::string> agentArgs(const LaunchArgs& a, const LaunchSetup& l, double epoch, int i) {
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
  if (!l.dds_config.empty()) {
    args.push_back("--dds-config");
    args.push_back(l.dds_config);
  }
  if (!a.mode.empty()) args.insert(args.end(), {"--mode", a.mode});
  if (a.delay_ms) args.insert(args.end(), {"--delay-ms", num(*a.delay_ms)});
  if (a.jitter_ms) args.insert(args.end(), {"--jitter-ms", num(*a.jitter_ms)});
  if (!a.security.empty()) {
    args.insert(args.end(), {"--security", std::filesystem::absolute(a.security).string()});
  }
  if (const auto cap = config::inputLimits().max_bytes; cap != config::InputLimits{}.max_bytes) {
    args.insert(args.end(), {"--max-input-mb", num(static_cast<double>(cap) / (1 << 20))});
  }
  if (a.vehicle == "px4") {  // all ready at their starts before anyone flies
    args.insert(args.end(),
                {"--vehicle", "px4", "--px4-instance", std::to_string(i), "--px4-tracking-bound-m",
                 num(a.px4_tracking_bound_m), "--wait-peers-s", num(kPx4StartupS)});
  }
  return args;
}

/// One `swarmplan agent` process per drone, its log in agents/agent_I.log. Called before this
/// process creates any DDS entity (a child would inherit its sockets); each agent gets SIGTERM
/// when the launcher dies (PR_SET_PDEATHSIG), so it ends its run cleanly instead of flying on.
std::vector<runtime::ChildProcess> spawnAgents(const LaunchArgs& a, const LaunchSetup& l,
                                               double epoch) {
  const std::string exe = runtime::selfExecutable();
  std::vector<runtime::ChildProcess> children;
  for (int i = 0; i < static_cast<int>(l.scenario.agents.size()); ++i) {
    children.emplace_back(exe, agentArgs(a, l, epoch, i),
                          fmt::format("{}/agents/agent_{}.log", a.out, i), SIGTERM);
  }
  return children;
}

// --- Stage 2: record ---

/// What happened to the processes while the recorder listened.
struct FlightRecord {
  std::vector<bool> killed;  ///< by the launcher (--kill-agent)
  std::string stopped_by;    ///< "", "timeout" or "signal N"
  double wall_time_s = 0.0;  ///< launch epoch to the recorder's stop
};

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

// --- Stage 4: writeLaunchRun ---

/// The recorded states on the common grid (>= 100 Hz, the log rate), from the launch epoch to
/// the last state heard or, for a drone that died, to the end of its last committed trajectory.
std::vector<analysis::StateSample> resampleStates(const config::Scenario& s,
                                                  const RecordedFlight& flight,
                                                  const std::vector<AgentProcessReport>& reports,
                                                  double wall_time_s, bool px4) {
  const dds::RecorderCounts& counts = flight.counts;
  runtime::StateResampler states = flight.states;
  double end_s = states.lastStampS(0.0);
  for (const auto& r : reports) {
    if (px4 || !r.continued_on_committed) continue;  // PX4: its odometry goes on
    const traj::UniformBspline committed = counts.last_committed.at(r.id).toBspline();
    states.setContinuation(r.id, committed);
    end_s = std::max(end_s, std::min(wall_time_s, committed.endTime()));
  }
  const double rate = std::max(100.0, s.simulation.log_rate_hz);  // states.csv: >= 100 Hz
  return states.resample(0.0, end_s, rate);
}

/// Writes states.csv (atomically); returns the flown paths (for flight.png).
std::vector<Path> writeStatesCsv(const std::string& out, std::size_t drones,
                                 const std::vector<analysis::StateSample>& grid) {
  std::vector<Path> paths(drones);
  AtomicFile file(out + "/states.csv");
  std::ostream& csv = file.stream();
  analysis::writeStatesHeader(csv);
  for (const auto& sample : grid) {
    analysis::writeStates(csv, sample);
    file.check();
    for (std::size_t i = 0; i < sample.positions.size(); ++i) {
      if (paths[i].empty() || (paths[i].back() - sample.positions[i]).norm() > 0.02) {
        paths[i].push_back(sample.positions[i]);
      }
    }
  }
  file.commit();
  return paths;
}

/// What the launcher measured itself, for the summary.
LaunchFigures launchFigures(const LaunchArgs& a, const FlightRecord& r,
                            const RecordedFlight& flight,
                            const std::vector<analysis::StateSample>& grid,
                            const std::vector<runtime::ChildProcess>& px4_children) {
  const dds::RecorderCounts& counts = flight.counts;
  LaunchFigures f;
  for (std::size_t k = 0; k < px4_children.size(); ++k) {  // per drone: its XRCE agent, its PX4
    const auto& e = px4_children[k].exit();
    if (e) (k % 2 == 0 ? f.xrce_agent_cpu_s : f.px4_cpu_s).push_back(e->cpuS());
  }
  f.wall_time_s = r.wall_time_s;
  f.recorded_s = grid.empty() ? 0.0 : grid.back().t_s;
  const auto lat = flight.trajectory_latency;
  f.latency_p50_ms = lat.p50_s * 1e3;
  f.latency_p99_ms = lat.p99_s * 1e3;
  f.latency_count = lat.count;
  const auto slat = flight.state_latency;
  f.state_latency_p50_ms = slat.p50_s * 1e3;
  f.state_latency_p99_ms = slat.p99_s * 1e3;
  f.states_recorded = counts.states;
  f.states_ignored = counts.states_ignored;
  f.trajectories_recorded = counts.trajectories;
  f.rejected = counts.rejected;
  f.recorder_rejected_by_reason = counts.rejected_by_reason;
  f.stopped_by = r.stopped_by;
  f.domain = a.domain;
  f.px4 = a.vehicle == "px4";
  return f;
}

void printLaunchResult(const std::string& out, const nlohmann::json& j, double wall_time_s) {
  fmt::print("  collision-free {}  obstacle-collision-free {}  all reached goal {}\n",
             j["collision_free"].get<bool>(), j["obstacle_collision_free"].get<bool>(),
             j["all_reached_goal"].get<bool>());
  fmt::print("  min inter-drone distance {}  mean travel time {:.2f} s\n",
             j["min_inter_agent_distance_m"].dump(), j["mean_travel_time_s"].get<double>());
  fmt::print(
      "  DDS one-way latency p50 {:.3f} ms p99 {:.3f} ms  CPU per drone {:.2f} s "
      "({:.0f}% of a core)  wall {:.1f} s\n",
      j["latency_ms"]["p50"].get<double>(), j["latency_ms"]["p99"].get<double>(),
      j["cpu_s"]["mean_per_agent"].get<double>(),
      100.0 * j["cpu_s"]["mean_per_agent_per_wall_s"].get<double>(), wall_time_s);
  if (j.contains("tracking_error_m") && j["tracking_error_m"].is_object()) {
    fmt::print(
        "  PX4 tracking error max {:.3f} m  p99 {:.3f} m (worst drone)  CPU per PX4 {:.0f}% "
        "+ its XRCE agent {:.0f}% of a core\n",
        j["tracking_error_m"]["max"].get<double>(), j["tracking_error_m"]["p99"].get<double>(),
        100.0 * j["px4_cpu_s"]["mean_per_instance_per_wall_s"].get<double>(),
        100.0 * j["px4_cpu_s"]["xrce_agent_mean_per_wall_s"].get<double>());
  }
  fmt::print(
      "  wrote {0}/summary.json {0}/states.csv {0}/trajectories.jsonl {0}/map.json "
      "{0}/flight.png {0}/agents/\n",
      out);
}

/// states.csv, trajectories.jsonl (commit_trajectories), map.json, flight.png and, last,
/// summary.json (launchSummary): the summary only exists when everything it describes was
/// written. partial_reason: why the recording is incomplete ("" for a launch that finished);
/// summary.json then says partial: true and why. With PX4, flight.states are PX4's odometry and
/// px4_children its processes (their CPU). Returns the summary.
nlohmann::json writeLaunchRun(const LaunchArgs& a, const config::Scenario& s, const FlightRecord& r,
                              const RecordedFlight& flight,
                              const std::vector<AgentProcessReport>& reports,
                              const std::function<void()>& commit_trajectories,
                              const std::string& partial_reason,
                              const std::vector<runtime::ChildProcess>& px4_children) {
  const auto grid = resampleStates(s, flight, reports, r.wall_time_s, a.vehicle == "px4");
  const std::vector<Path> paths = writeStatesCsv(a.out, s.agents.size(), grid);
  commit_trajectories();
  writeFileAtomically(a.out + "/map.json", map::toJson(s.world).dump(1) + "\n");
  nlohmann::json j =
      launchSummary(a.out, s, reports, launchFigures(a, r, flight, grid, px4_children));
  j["partial"] = !partial_reason.empty();
  if (!partial_reason.empty()) j["partial_reason"] = partial_reason;
  run::drawFlight(s, paths, a.out + "/flight.png",
                  fmt::format("{} | DDS runtime | mode {} | delay {} ms | collision-free {}",
                              s.name, swarm::toString(s.delay_check.check.mode), s.network.delay_ms,
                              j["collision_free"].get<bool>() ? "yes" : "NO"));
  writeJson(a.out, "summary.json", j);
  if (!a.quiet) printLaunchResult(a.out, j, r.wall_time_s);
  // Finalized: the write-ahead log is no longer needed (launch.json stays: what was flown).
  std::error_code ec;
  std::filesystem::remove(std::filesystem::path(a.out) / kRecordingLog, ec);
  return j;
}

/// Prints the drones that did not make it; the launch's exit status: 0 when every drone reached
/// its goal and no process died, else 1.
int launchExit(const nlohmann::json& j) {
  for (const auto& d : j["agents_short_of_goal"]) {
    fmt::print(stderr, "drone {} did not reach its goal: {}\n", d["id"].get<int>(),
               d["outcome"].get<std::string>());
  }
  return j["all_agents_succeeded"].get<bool>() ? 0 : 1;
}

/// --recover DIR: completes the run directory of a launch that died (SIGKILL, OOM, power) from
/// DIR/launch.json, DIR/recording.log and the agents' JSON; summary.json says partial: true.
int recoverLaunch(const LaunchArgs& args) {
  const std::string& dir = args.recover;
  const LaunchManifest m = readLaunchManifest(dir);
  if (std::filesystem::exists(dir + "/summary.json") &&
      !std::filesystem::exists(std::filesystem::path(dir) / kRecordingLog)) {
    throw UsageError(fmt::format("{}: the launch finished (summary.json is written): nothing to "
                                 "recover",
                                 dir));
  }
  config::Scenario s = config::parseScenario(m.scenario_text, m.scenario_file);
  applyLaunchOverrides(s, m.mode, m.delay_ms, m.jitter_ms);
  const RecoveredFlight rec = recoverFlight(dir, s);
  const std::vector<AgentProcessReport> reports = recoveredReports(dir, s, rec.flight.counts);
  LaunchArgs a = args;
  a.out = dir;
  a.domain = m.domain;
  FlightRecord r;
  r.killed.assign(s.agents.size(), false);
  r.stopped_by = "launcher died";
  r.wall_time_s = rec.last_stamp_s;
  // The dead launcher's temporaries (its unfinished trajectories.jsonl): the log has it all.
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(".trajectories.jsonl.tmp.") || name.starts_with(".states.csv.tmp.")) {
      std::filesystem::remove(e.path());
    }
  }
  const auto commit = [&] {
    AtomicFile file(dir + "/trajectories.jsonl");
    for (const auto& line : rec.trajectory_lines) file.stream() << line << '\n';
    file.commit();
  };
  const std::string reason = fmt::format(
      "the launcher ended before finalizing the run; recovered by 'swarmplan launch --recover' "
      "from {} ({} lines, {} unreadable) and the agents' JSON: the recording ends at t = {:.2f} s",
      kRecordingLog, rec.log_lines, rec.bad_lines, rec.last_stamp_s);
  if (!a.quiet) fmt::print("recover: {}: {}\n", dir, reason);
  return launchExit(writeLaunchRun(a, s, r, rec.flight, reports, commit, reason, {}));
}

int runLaunch(const LaunchArgs& a) {
  if (!a.recover.empty()) return recoverLaunch(a);
  if (a.scenario.empty()) throw UsageError("launch: a scenario file (or --recover DIR) is required");
  const LaunchSetup l = prepareLaunch(a);
  const config::Scenario& s = l.scenario;
  makeOutputDir(a.out);
  makeOutputDir(a.out + "/agents");
  runtime::installStopHandlers();

  const double epoch = dds::wallClockS();
  writeLaunchManifest(a.out, {std::filesystem::absolute(a.scenario).string(),
                              config::readInputFile(a.scenario, "scenario"), a.mode, a.delay_ms,
                              a.jitter_ms, a.domain, epoch, l.timeout_s});
  const std::function<double()> clock = [epoch] { return dds::wallClockS() - epoch; };
  if (!a.quiet) {
    fmt::print("launch: {} ({} drones), mode {}, delay {} ms, DDS domain {}, timeout {} s\n",
               s.name, s.agents.size(), swarm::toString(s.delay_check.check.mode),
               s.network.delay_ms, a.domain, l.timeout_s);
    std::fflush(stdout);
  }
  // The agents first, then the recorder's participant: a child forked after a DDS entity exists
  // would share its sockets. The agents load the scenario, build their maps and wait for each
  // other (--wait-peers-s) before flying, so the recorder is listening long before they move.
  std::vector<runtime::ChildProcess> px4_children;  // the XRCE agent and one PX4 per drone
  if (!l.px4_kit.empty()) {
    px4_children = startPx4Sitl({l.px4_kit, a.out, static_cast<int>(s.agents.size()), a.domain,
                                 10000 + 64 * a.domain, a.px4_params});
    if (!a.quiet)
      fmt::print("  PX4 SITL: {} instances from {} (logs in {}/px4/)\n", s.agents.size(), l.px4_kit,
                 a.out);
  }
  std::vector<runtime::ChildProcess> children = spawnAgents(a, l, epoch);
  std::vector<Vec3> starts;
  for (const auto& spec : s.agents) starts.push_back(spec.start);
  dds::ParticipantOptions popt;
  popt.domain_id = a.domain;
  popt.config = l.dds_config;
  if (!a.security.empty()) popt.security = {a.security, dds::kRecorderIdentity};
  dds::SwarmRecorder recorder(popt, starts, a.out + "/trajectories.jsonl", clock,
                              setup::messageCheckOptions(s),  // roster and plausibility
                              a.out + "/" + kRecordingLog);
  recorder.start();
  std::unique_ptr<dds::Px4Recorder> px4;
  if (!l.px4_kit.empty()) {
    px4 = std::make_unique<dds::Px4Recorder>(dds::ParticipantOptions{a.domain, "", {}}, starts,
                                             clock);
    px4->start();
  }
  const FlightRecord r = record(a, l.timeout_s, children, recorder, clock, px4.get());
  if (px4) px4->stop();
  stopProcesses(px4_children, kGraceS);
  const std::vector<AgentProcessReport> reports = reapAgents(a.out, children, r, recorder.counts());
  RecordedFlight flight = recordedFlight(recorder);
  if (px4) flight.states = px4->flight(px4LandStarts(reports));  // PX4's odometry
  const nlohmann::json j = writeLaunchRun(a, s, r, flight, reports,
                                          [&] { recorder.commitTrajectories(); }, "", px4_children);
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
      "drone's counters and log). Ctrl-C stops every drone and still writes what was recorded; a "
      "killed launcher leaves DIR/recording.log for --recover. Exit status: 0 every drone at its "
      "goal, 1 a drone short of its goal or a process that died, 2 bad input, 128+N stopped by "
      "signal N");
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
  cmd->add_option("--security", a->security,
                  "DDS Security: every drone flies as identity drone_<id>, the recorder as "
                  "'recorder', with the credentials in this directory ('swarmplan security "
                  "init')");
  cmd->add_flag("--quiet", a->quiet, "Only print errors");
  cmd->add_option("--vehicle", a->vehicle,
                  "simulated, or px4: one PX4 SITL instance (SIH) per drone and the Micro "
                  "XRCE-DDS Agent from the PX4 kit, each agent flying its PX4 offboard; states.csv "
                  "from PX4's odometry (docs/px4.md)")
      ->check(CLI::IsMember({"simulated", "px4"}))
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
