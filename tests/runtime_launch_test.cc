// The distributed runtime end to end: `swarmplan launch` starts one `swarmplan agent` process per
// drone over Cyclone DDS on loopback (own domain per test process), records the flight and
// writes the run directory of `swarmplan sim`.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli_test_util.h"
#include "dds_test_util.h"
#include "swarmplan/analysis/flight_metrics.h"
#include "swarmplan/analysis/states_csv.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/run/run_summary.h"
#include "swarmplan/runtime/child_process.h"
#include "swarmplan/setup/agent_stats_json.h"
#include "test_scale.h"

namespace swarmplan::testing {
namespace {

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return nlohmann::json::parse(in);
}

std::string launchArgs(const std::string& out, int domain) {
  return fmt::format(
      "launch {} --out {} --domain {} --dds-config {} --timeout-s {} --plan-budget-ms {} "
      "--linger-s 0.5 --quiet --insecure",  // DDS Security: dds_security_test.cc
      sourcePath("configs/scenarios/launch3.yaml"), out, domain,
      sourcePath("configs/dds/loopback.xml"), scaled(40, 90), scaled(100, 400));
}

TEST(RuntimeLaunch, ThreeDronesReachGoalsAndSummaryMatchesStates) {
  const std::string out = tempDir("launch3");
  const int domain = useLoopbackDomain();
  const CliResult r = runCli(launchArgs(out, domain));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"summary.json", "states.csv", "trajectories.jsonl", "map.json",
                        "flight.png", "agents/agent_0.json"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  }
  const nlohmann::json j = readJson(out + "/summary.json");
  EXPECT_EQ(j["runtime"], "dds");
  EXPECT_EQ(j["security"]["enabled"], false) << j["security"];  // --insecure
  EXPECT_FALSE(std::filesystem::exists(out + "/security")) << "credentials made for --insecure";
  EXPECT_TRUE(j["collision_free"].get<bool>()) << j.dump(2);
  EXPECT_TRUE(j["obstacle_collision_free"].get<bool>());
  EXPECT_TRUE(j["all_reached_goal"].get<bool>()) << j.dump(2);
  ASSERT_EQ(j["agents"].size(), 3u);
  for (const auto& a : j["agents"]) {
    EXPECT_EQ(a["exit_reason"], "reached_goal");
    EXPECT_GT(a["cpu_s"].get<double>(), 0.0);
    EXPECT_GT(a["replans"].get<int>(), 0);
    // Malformed samples: none. (The agent's PeerStore may drop a stale committed copy that a
    // late-joining reader gets after a newer message; that is correct and not asserted.)
    EXPECT_EQ(a["messages_rejected_by_transport"].get<int>(), 0);
    EXPECT_GT(a["latency_ms"]["count"].get<int>(), 0);
    // Every Agent counter, as the simulator reports them (setup::toJson).
    const nlohmann::json stats_keys = setup::toJson(swarm::AgentStats{});
    for (const auto& item : stats_keys.items()) {
      EXPECT_TRUE(a.contains(item.key()) && !a[item.key()].is_null()) << item.key();
    }
  }
  EXPECT_GT(j["latency_ms"]["p99"].get<double>(), 0.0);
  EXPECT_GE(j["latency_ms"]["p99"].get<double>(), j["latency_ms"]["p50"].get<double>());

  // The summary's metrics are those of the written states.
  const config::Scenario s = config::loadScenario(sourcePath("configs/scenarios/launch3.yaml"));
  const nlohmann::json re = run::recomputeFromStates(out, s);
  for (const char* key :
       {"collision_free", "collision_pairs", "obstacle_collision_free", "all_reached_goal",
        "min_inter_agent_distance_m", "mean_travel_time_s", "mean_stops"}) {
    EXPECT_EQ(j[key], re[key]) << key;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(j["agents"][i]["travel_time_s"], re["agents"][i]["travel_time_s"]);
    EXPECT_EQ(j["agents"][i]["path_length_m"], re["agents"][i]["path_length_m"]);
  }
  // Every drone at the same instants, on a 100 Hz grid.
  const auto states = analysis::readStatesCsv(out + "/states.csv");
  ASSERT_GT(states.size(), 200u);
  for (std::size_t k = 1; k < states.size(); ++k) {
    ASSERT_EQ(states[k].positions.size(), 3u);
    ASSERT_NEAR(states[k].t_s - states[k - 1].t_s, 0.01, 1e-6) << k;
  }
  std::ifstream csv(out + "/states.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,agent,x,y,z,vx,vy,vz");
  if (HasFailure()) std::cerr << r.output << '\n' << j.dump(2) << '\n';
}

TEST(RuntimeLaunch, KilledDroneLeavesTheOthersSafe) {
  if (smallScale()) {
    GTEST_SKIP() << "real-time fault test skipped under sanitizers: planning is ~10x slower there, "
                    "so with the CI's parallel load the kill may not land mid-flight and drones "
                    "may miss real-time deadlines (it passed 2 of 2 runs under ASan here)";
  }
  const std::string out = tempDir("launch3_kill");
  const int domain = useLoopbackDomain();
  const CliResult r = runCli(launchArgs(out, domain) + " --kill-agent 1 --kill-after-s 2.5");
  // A drone died: the launch is no success, and the dead drone is never at its goal (however
  // its last committed trajectory ends).
  ASSERT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("drone 1 did not reach its goal: killed by signal 9"), std::string::npos)
      << r.output;
  const nlohmann::json j = readJson(out + "/summary.json");
  ASSERT_EQ(j["agents"].size(), 3u);
  EXPECT_TRUE(j["agents"][1]["killed_by_launcher"].get<bool>());
  EXPECT_NE(j["agents"][1]["process_exit"].get<std::string>().find("signal 9"), std::string::npos);
  EXPECT_FALSE(j["agents"][1]["reached_goal"].get<bool>());
  // Not credited with its continuation's arrival either: it took the whole recording.
  EXPECT_DOUBLE_EQ(j["agents"][1]["travel_time_s"].get<double>(), j["sim_time_s"].get<double>());
  EXPECT_FALSE(j["all_reached_goal"].get<bool>());
  EXPECT_FALSE(j["all_agents_succeeded"].get<bool>());
  EXPECT_EQ(j["agents_died"], nlohmann::json::array({1}));
  ASSERT_GE(j["agents_short_of_goal"].size(), 1u);
  EXPECT_EQ(j["agents_short_of_goal"][0]["id"], 1);
  EXPECT_FALSE(j["partial"].get<bool>());
  EXPECT_FALSE(std::filesystem::exists(out + "/recording.log")) << "finalized: the log is gone";
  // After its death the killed drone is recorded flying its last committed trajectory (what the
  // others keep as an obstacle): nobody came closer to it, or to each other, than the radii.
  EXPECT_EQ(j["agents"][1]["states_after_death"], "last committed trajectory");
  EXPECT_TRUE(j["collision_free"].get<bool>()) << j["min_inter_agent_distance_m"];
  for (int i : {0, 2}) {
    const auto& a = j["agents"][static_cast<std::size_t>(i)];
    EXPECT_EQ(a["process_exit"], "exit code 0") << i;  // no crash
    EXPECT_GE(a["peers_lost"].get<int>(), 1) << i;     // the silence was noticed
    EXPECT_FALSE(a["obstacle_collision"].get<bool>()) << i;
    const std::string reason = a["exit_reason"];
    EXPECT_TRUE(reason == "reached_goal" || reason == "timeout") << reason;
  }
  // No collision between the survivors (their recorded states).
  const config::Scenario s = config::loadScenario(sourcePath("configs/scenarios/launch3.yaml"));
  analysis::MetricsAccumulator acc({s.agents[0].goal, s.agents[2].goal},
                                   {s.vehicle.radius_m, s.vehicle.radius_m}, &s.world.obstacles,
                                   {});
  for (const auto& st : analysis::readStatesCsv(out + "/states.csv")) {
    acc.add(st.t_s, {st.positions[0], st.positions[2]}, {st.velocities[0], st.velocities[2]});
  }
  EXPECT_TRUE(acc.result().collisionFree());
  EXPECT_TRUE(acc.result().obstacleCollisionFree());
  if (HasFailure()) std::cerr << r.output << '\n' << j.dump(2) << '\n';
}

/// The pids whose parent is `parent` (from /proc/PID/stat).
std::vector<pid_t> childrenOf(pid_t parent) {
  std::vector<pid_t> kids;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "stat");
    std::string stat;
    std::getline(in, stat);
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) kids.push_back(std::stoi(name));
  }
  return kids;
}

TEST(RuntimeLaunch, AgentsStopWhenTheLauncherIsKilled) {
  // SIGKILL of the launcher must not leave its drones flying unobserved: each agent gets SIGTERM
  // (PR_SET_PDEATHSIG), ends its run cleanly and writes its counters. This test process becomes
  // the subreaper, so the orphaned agents are reparented to it and can be waited for.
  const std::string out = tempDir("launch3_launcher_killed");
  const int domain = useLoopbackDomain();
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  std::vector<std::string> args = {"launch",       sourcePath("configs/scenarios/launch3.yaml"),
                                   "--out",        out,
                                   "--domain",     std::to_string(domain),
                                   "--dds-config", sourcePath("configs/dds/loopback.xml"),
                                   "--timeout-s",  "120",
                                   "--linger-s",
                                   "60",  // without a stop they would stay for a minute
                                   "--quiet",      "--insecure"};
  runtime::ChildProcess launcher(SWARMPLAN_CLI, args, out + "/launcher.log");
  std::vector<pid_t> agents;
  ASSERT_TRUE(waitFor(
      [&] {
        agents = childrenOf(launcher.pid());
        return agents.size() == 3;
      },
      scaled(20, 60)))
      << "the launcher did not start 3 agents";
  // Let them start flying (they wait for each other first), then kill the launcher.
  std::this_thread::sleep_for(std::chrono::seconds(scaled(4, 8)));
  launcher.signal(SIGKILL);
  ASSERT_TRUE(waitFor([&] { return launcher.poll().has_value(); }, 5.0));
  const double killed_at = dds::steadyClockS();
  std::map<pid_t, int> exits;  // pid -> wait status
  const bool all_ended = waitFor(
      [&] {
        for (pid_t p : agents) {
          int status = 0;
          if (!exits.contains(p) && waitpid(p, &status, WNOHANG) == p) exits[p] = status;
        }
        return exits.size() == agents.size();
      },
      scaled(10, 30));
  const double took = dds::steadyClockS() - killed_at;
  for (pid_t p : agents) {
    if (!exits.contains(p)) {
      kill(p, SIGKILL);
      waitpid(p, nullptr, 0);
    }
  }
  prctl(PR_SET_CHILD_SUBREAPER, 0);
  ASSERT_TRUE(all_ended) << "agents still flying " << took << " s after the launcher died";
  std::cout << "the agents ended " << took << " s after the launcher died\n";
  // Each ended through its normal path: 0 when stopped at rest at its goal (lingering), 143
  // (stopped by SIGTERM) short of it, as its own JSON says.
  std::map<int, int> codes;  // exit code -> agents
  for (const auto& [pid, status] : exits) {
    EXPECT_TRUE(WIFEXITED(status)) << "agent " << pid << " did not end cleanly: status " << status;
    if (WIFEXITED(status)) ++codes[WEXITSTATUS(status)];
  }
  std::map<int, int> reported;
  for (int i = 0; i < 3; ++i) {
    const std::string f = fmt::format("{}/agents/agent_{}.json", out, i);
    ASSERT_TRUE(std::filesystem::exists(f)) << f;
    const nlohmann::json j = readJson(f);
    EXPECT_EQ(j["exit_reason"], "signal 15") << j.dump(2);
    const int code = j["exit_code"].get<int>();
    EXPECT_TRUE(code == 0 || code == 143) << j.dump(2);
    EXPECT_EQ(j["reached_goal"].get<bool>(), code == 0);
    ++reported[code];
  }
  EXPECT_EQ(codes, reported);
  EXPECT_FALSE(std::filesystem::exists(out + "/summary.json")) << "the launcher never finished";
  EXPECT_FALSE(std::filesystem::exists(out + "/states.csv"));

  // Nothing is lost: the write-ahead log completes the run directory, marked partial.
  ASSERT_TRUE(std::filesystem::exists(out + "/recording.log"));
  ASSERT_TRUE(std::filesystem::exists(out + "/launch.json"));
  const CliResult rec = runCli("launch --recover " + out + " --quiet");
  EXPECT_EQ(rec.exit_code, reported[0] == 3 ? 0 : 1) << rec.output;
  const nlohmann::json j = readJson(out + "/summary.json");
  EXPECT_TRUE(j["partial"].get<bool>());
  EXPECT_NE(j["partial_reason"].get<std::string>().find("recovered by 'swarmplan launch --recover'"),
            std::string::npos);
  EXPECT_EQ(j["stopped_by"], "launcher died");
  EXPECT_EQ(j["security"]["enabled"], false) << "launch.json's --insecure lost";
  EXPECT_EQ(j["agents_died"], nlohmann::json::array());  // each wrote its JSON: none died
  EXPECT_EQ(j["agents_short_of_goal"].size(), static_cast<std::size_t>(reported[143]));
  // The recording reaches the kill (>= 4 s of flight) and is the same format as any launch.
  const auto states = analysis::readStatesCsv(out + "/states.csv");
  ASSERT_FALSE(states.empty());
  EXPECT_GT(states.back().t_s, 3.0);
  EXPECT_GT(j["recorder"]["trajectories"].get<int>(), 3);
  EXPECT_FALSE(readAll(out + "/trajectories.jsonl").empty());
  for (const auto& e : std::filesystem::directory_iterator(out)) {
    EXPECT_NE(e.path().filename().string().rfind(".trajectories.jsonl.tmp", 0), 0u)
        << "the dead launcher's temporary is left: " << e.path();
  }
  const CliResult view = runCli("view " + out);
  EXPECT_EQ(view.exit_code, 0) << view.output;
  EXPECT_NE(readAll(out + "/view.html").find("\"partial\":true"), std::string::npos)
      << "the replay does not say the recording is partial";
  const CliResult again = runCli("launch --recover " + out);
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find("nothing to recover"), std::string::npos) << again.output;
}

TEST(RuntimeLaunch, DronesShortOfTheirGoalFailTheLaunch) {
  // 3 s are not enough for the ~7 s crossing: every agent times out (exit 3) and says so, and
  // the launch exits 1 with every drone listed.
  const std::string out = tempDir("launch3_timeout");
  const int domain = useLoopbackDomain();
  const CliResult r = runCli(fmt::format(
      "launch {} --out {} --domain {} --dds-config {} --timeout-s 3 --linger-s 0.5 --quiet "
      "--insecure",
      sourcePath("configs/scenarios/launch3.yaml"), out, domain,
      sourcePath("configs/dds/loopback.xml")));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const nlohmann::json j = readJson(out + "/summary.json");
  EXPECT_FALSE(j["all_reached_goal"].get<bool>());
  EXPECT_EQ(j["agents_short_of_goal"].size(), 3u) << j.dump(2);
  for (const auto& a : j["agents"]) {
    EXPECT_EQ(a["outcome"], "timeout") << a.dump(2);
    EXPECT_EQ(a["process_exit"], "exit code 3");
    EXPECT_FALSE(a["reached_goal"].get<bool>());
  }
  EXPECT_NE(r.output.find("drone 0 did not reach its goal: timeout"), std::string::npos)
      << r.output;
}

TEST(RuntimeCli, RecoverRefusesWhatIsNoKilledLaunch) {
  const std::string dir = tempDir("recover_empty");
  CliResult r = runCli("launch --recover " + dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no launch.json: not the run directory of a swarmplan launch"),
            std::string::npos)
      << r.output;
  r = runCli("launch --recover " + dir + "/nope");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no such run directory"), std::string::npos) << r.output;
  r = runCli("launch");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("a scenario file (or --recover DIR) is required"), std::string::npos)
      << r.output;
}

TEST(RuntimeCli, PerceptionIsRefused) {
  // The DDS runtime plans on the ground truth only: a scenario with perception is refused before
  // anything starts, rather than flown without its sensing.
  const std::string dir = tempDir("dds_perception");
  const std::string scen = dir + "/launch3_perception.yaml";
  {
    std::ifstream in(sourcePath("configs/scenarios/launch3.yaml"));
    std::ofstream out(scen);
    out << in.rdbuf() << "perception: on\n";
  }
  const std::string expected =
      scen + ": perception.enabled: on is not supported by the DDS runtime (use swarmplan sim)";
  for (const std::string& cmd : {"agent " + scen + " --id 0 --quiet --insecure",
                                 "launch " + scen + " --out " + dir + "/run --quiet"}) {
    const CliResult r = runCli(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << '\n' << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << cmd << '\n' << r.output;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/run")) << "refused before writing anything";
}

TEST(RuntimeCli, ClockOffsetShiftsTheDronesTimeBase) {
  // One drone alone, its clock 5 s ahead of the run's epoch: everything it stamps is 5 s later
  // (its start, its states, its trajectories), as a clock that disagrees with its peers' would.
  const std::string dir = tempDir("agent_clock_offset");
  const std::string scen = sourcePath("configs/scenarios/launch3.yaml");
  const int domain = useLoopbackDomain();
  double start[2] = {0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    const std::string json = fmt::format("{}/agent_{}.json", dir, k);
    const double epoch = std::chrono::duration<double>(
                             std::chrono::system_clock::now().time_since_epoch())
                             .count();
    const CliResult r = runCli(fmt::format(
        "agent {} --id 0 --domain {} --dds-config {} --epoch-s {:.3f} --clock-offset-ms {} "
        "--timeout-s 1 --wait-peers-s 0.1 --linger-s 0 --quiet --insecure --out {}",
        scen, domain, sourcePath("configs/dds/loopback.xml"), epoch, k == 0 ? 0 : 5000, json));
    EXPECT_EQ(r.exit_code, 3) << r.output;  // alone, 1 s: a timeout short of its goal
    start[k] = readJson(json)["start_s"].get<double>();
  }
  EXPECT_LT(std::abs(start[0]), 2.0);
  EXPECT_GT(start[1] - start[0], 4.0);
  EXPECT_LT(start[1] - start[0], 6.0);
  EXPECT_EQ(runCli("agent " + scen + " --id 0 --clock-offset-ms 1e9 --insecure").exit_code, 2);
}

TEST(RuntimeCli, BadOptionsExitTwo) {
  const std::string scen = sourcePath("configs/scenarios/launch3.yaml");
  const CliResult id = runCli("agent " + scen + " --id 7 --insecure");
  EXPECT_EQ(id.exit_code, 2);
  EXPECT_NE(id.output.find("--id 7"), std::string::npos) << id.output;
  EXPECT_EQ(runCli("agent " + scen + " --insecure").exit_code, 2);  // --id required
  EXPECT_EQ(runCli("agent " + scen + " --id 0 --domain 999 --insecure").exit_code, 2);
  const CliResult cfg =
      runCli("agent " + scen + " --id 0 --dds-config /nonexistent.xml --insecure");
  EXPECT_EQ(cfg.exit_code, 2);
  EXPECT_NE(cfg.output.find("/nonexistent.xml"), std::string::npos) << cfg.output;
  const CliResult k =
      runCli("launch " + scen + " --out " + tempDir("launch_bad") + " --kill-agent 5");
  EXPECT_EQ(k.exit_code, 2);
  EXPECT_NE(k.output.find("--kill-agent 5"), std::string::npos) << k.output;
  EXPECT_EQ(runCli("launch " + scen + " --timeout-s -1").exit_code, 2);
  EXPECT_EQ(runCli("agent --help").exit_code, 0);
  EXPECT_EQ(runCli("launch --help").exit_code, 0);
}

}  // namespace
}  // namespace swarmplan::testing
