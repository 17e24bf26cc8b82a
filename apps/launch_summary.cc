#include "launch_summary.h"

#include <algorithm>
#include <map>

#include "swarmplan/common/stats.h"
#include "swarmplan/common/version.h"
#include "swarmplan/runtime/drone_outcome.h"
#include "swarmplan/run/run_summary.h"
#include "swarmplan/setup/agent_stats_json.h"

namespace swarmplan::apps {
namespace {

nlohmann::json orNull(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) ? j[key] : nlohmann::json(nullptr);
}

/// Copies a drone's Agent counters (the keys of setup::toJson) into its summary entry `j`.
void copyAgentStats(const nlohmann::json& counters, nlohmann::json& j) {
  const nlohmann::json keys = setup::toJson(swarm::AgentStats{});
  for (const auto& item : keys.items()) j[item.key()] = orNull(counters, item.key().c_str());
}

/// What launchSummary sums over the drones.
struct Totals {
  std::vector<double> compute_ms, cpu_s, cpu_per_s, p50s, p99s;
  int peers_lost = 0;
  nlohmann::json died = nlohmann::json::array();
  nlohmann::json short_of_goal = nlohmann::json::array();
};

/// Drone a's counters and process figures into its summary entry `j`, and into the totals.
void mergeAgent(const AgentProcessReport& a, const LaunchFigures& f, nlohmann::json& j, Totals& t) {
  const nlohmann::json& c = a.counters;
  copyAgentStats(c, j);
  for (const char* key : {"messages_rejected",
                          "messages_rejected_by_transport",
                          "messages_rejected_by_reason",
                          "jerk_integral_m2ps5",
                          "max_tracking_error_m",
                          "exit_reason",
                          "exit_detail",
                          "peers_lost",
                          "lost_peer_ids",
                          "latency_ms",
                          "state_latency_ms",
                          "rejected_messages_by_reason",
                          "publish_lag_ms",
                          "max_control_lag_ms",
                          "flight_start_s",
                          "reached_s",
                          "vehicle",
                          "tracking_error_m",
                          "tracking_brakes",
                          "vehicle_error",
                          "land_start_s",
                          "tracking_lag_ms",
                          "command_ack_ms",
                          "clock_offset_ms",
                          "clock_offsets",
                          "clock_beyond_limit",
                          "clock_sync",
                          "clock_sync_wait_s",
                          "clock_unmeasured_at_start"}) {
    j[key] = orNull(c, key);
  }
  j["messages_rejected_sender_identity"] = orNull(c, "messages_rejected_sender_identity");
  if (c.is_object() && c.contains("compute_ms_samples")) {
    for (double v : c["compute_ms_samples"]) t.compute_ms.push_back(v);
  }
  if (c.is_object() && c.contains("latency_ms") && c["latency_ms"]["count"].get<int>() > 0) {
    t.p50s.push_back(c["latency_ms"]["p50"].get<double>());
    t.p99s.push_back(c["latency_ms"]["p99"].get<double>());
  }
  if (c.is_object() && c.contains("peers_lost")) t.peers_lost += c["peers_lost"].get<int>();
  j["killed_by_launcher"] = a.killed_by_launcher;
  const AgentVerdict v = agentVerdict(a);
  j["outcome"] = v.outcome;
  // At the goal by the states AND by the drone's own account: a drone that died is never there,
  // however its last committed trajectory ends.
  const bool reached = j.value("reached_goal", false) && v.reached_goal;
  // Not there: its travel time is the whole recording, as for any drone that never arrives
  // (not the instant its continuation reached the goal).
  if (!reached && j.value("reached_goal", false)) j["travel_time_s"] = f.recorded_s;
  j["reached_goal"] = reached;
  if (v.died) t.died.push_back(a.id);
  if (!reached) {
    // With the drone's own reason when it gave one (e.g. the peer and offset of exit 6).
    const std::string detail = c.is_object() ? c.value("exit_detail", std::string()) : "";
    t.short_of_goal.push_back(
        {{"id", a.id}, {"outcome", detail.empty() ? v.outcome : v.outcome + ": " + detail}});
  }
  j["states_after_death"] = f.px4                      ? "PX4 odometry"
                            : a.continued_on_committed ? "last committed trajectory"
                                                       : "none";
  if (!a.exit) {
    j["process_exit"] = nullptr;
    j["cpu_s"] = nullptr;
    return;
  }
  j["process_exit"] = a.exit->describe();
  j["cpu_s"] = a.exit->cpuS();
  j["cpu_user_s"] = a.exit->user_cpu_s;
  j["cpu_system_s"] = a.exit->system_cpu_s;
  j["max_rss_mb"] = a.exit->max_rss_mb;
  t.cpu_s.push_back(a.exit->cpuS());
  const double wall =
      c.is_object() && c.contains("wall_time_s") ? c["wall_time_s"].get<double>() : f.wall_time_s;
  j["cpu_s_per_wall_s"] = a.exit->cpuS() / std::max(wall, 1e-9);
  t.cpu_per_s.push_back(a.exit->cpuS() / std::max(wall, 1e-9));
}

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

double maxOrZero(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

/// What the drones accepted from the radio, over all drones (as the simulator's "inbound").
nlohmann::json inboundTotals(const std::vector<AgentProcessReport>& agents) {
  std::vector<double> latency_ms;
  int late = 0;
  double final_ms = 0.0, max_ms = 0.0;
  std::map<std::string, int> rejected;
  for (const auto& a : agents) {
    const nlohmann::json& c = a.counters;
    if (!c.is_object()) continue;
    if (c.contains("message_latency_ms_samples")) {
      for (double v : c["message_latency_ms_samples"]) latency_ms.push_back(v);
    }
    if (c.contains("late_beyond_dc")) late += c["late_beyond_dc"].get<int>();
    if (c.contains("delta_dc_ms")) {
      final_ms = std::max(final_ms, c["delta_dc_ms"]["final"].get<double>());
      max_ms = std::max(max_ms, c["delta_dc_ms"]["max"].get<double>());
    }
    if (c.contains("rejected_messages_by_reason")) {
      for (const auto& [reason, n] : c["rejected_messages_by_reason"].items()) {
        rejected[reason] += n.get<int>();
      }
    }
  }
  return {{"message_latency_ms", setup::latencyJson(latency_ms)},
          {"late_beyond_dc", late},
          {"delta_dc_ms", {{"final_max", final_ms}, {"max", max_ms}}},
          {"rejected_messages_by_reason", rejected}};
}

}  // namespace

AgentVerdict agentVerdict(const AgentProcessReport& a) {
  AgentVerdict v;
  const nlohmann::json& c = a.counters;
  if (a.exit) {
    v.outcome = runtime::describeAgentExit(a.exit->exit_code, a.exit->term_signal);
    v.reached_goal = a.exit->term_signal == 0 && a.exit->exit_code == runtime::kExitReachedGoal;
    const int code = a.exit->exit_code;
    const bool flight_outcome = code == runtime::kExitReachedGoal ||
                                code == runtime::kExitTimeout || code == runtime::kExitBlocked ||
                                code == runtime::kExitClockOffset ||
                                code > runtime::kExitSignalBase;
    v.died = a.exit->term_signal != 0 || !flight_outcome;
  } else if (c.is_object() && c.contains("outcome") && c["outcome"].is_string()) {
    // Recovered run: the launcher never reaped the process; the drone's own JSON says how it
    // ended (it wrote it, so it did not die).
    v.outcome = c["outcome"].get<std::string>() + " (the agent's JSON; its exit status is unknown)";
    v.reached_goal = c.value("reached_goal", false) == true && c["outcome"] == "reached_goal";
  } else {
    v.outcome = "unknown: no exit status and no agent JSON (died with the launcher?)";
    v.died = true;
  }
  if (a.killed_by_launcher) v.outcome += " (killed by the launcher: --kill-agent)";
  return v;
}

nlohmann::json launchSummary(const std::string& run_dir, const config::Scenario& s,
                             const std::vector<AgentProcessReport>& agents,
                             const LaunchFigures& f) {
  nlohmann::json summary = run::recomputeFromStates(run_dir, s);
  Totals t;
  for (const auto& a : agents)
    mergeAgent(a, f, summary["agents"][static_cast<std::size_t>(a.id)], t);
  summary["runtime"] = "dds";
  run::addRunHeader(summary, s, config::toString(config::ComputeModel::kMeasured), t.compute_ms);
  summary["sim_time_s"] = f.recorded_s;
  summary["wall_time_s"] = f.wall_time_s;
  summary["real_time_factor"] = f.recorded_s / std::max(f.wall_time_s, 1e-9);
  summary["metrics_rate_hz"] = std::max(100.0, s.simulation.log_rate_hz);  // the states.csv grid
  // One-way DDS latency of trajectory messages (receive - stamp, before the injected delay):
  // every drone's p50 / p99, summarized over the drones, and the recorder's own view.
  summary["latency_ms"] = {
      {"p50", median(t.p50s)},
      {"p99", maxOrZero(t.p99s)},
      {"note", "p50: median of the drones' p50, p99: max of the drones' p99"},
      {"recorder",
       {{"p50", f.latency_p50_ms}, {"p99", f.latency_p99_ms}, {"count", f.latency_count}}},
      {"states_recorder", {{"p50", f.state_latency_p50_ms}, {"p99", f.state_latency_p99_ms}}}};
  summary["cpu_s"] = {{"mean_per_agent", mean(t.cpu_s)},
                      {"max_per_agent", maxOrZero(t.cpu_s)},
                      {"total", mean(t.cpu_s) * static_cast<double>(t.cpu_s.size())},
                      {"mean_per_agent_per_wall_s", mean(t.cpu_per_s)}};
  summary["peers_lost"] = t.peers_lost;  // sum over the drones of the peers each noticed lost
  // Processes that ended by a signal (killed, crashed) or failed (an error exit, credentials),
  // and every drone that is not at its goal, with how it ended.
  summary["agents_died"] = t.died;
  summary["agents_short_of_goal"] = t.short_of_goal;
  summary["all_reached_goal"] = t.short_of_goal.empty();
  std::vector<double> travel;
  for (const auto& a : summary["agents"]) travel.push_back(a.value("travel_time_s", 0.0));
  summary["mean_travel_time_s"] = mean(travel);
  summary["all_agents_succeeded"] = t.short_of_goal.empty() && t.died.empty();
  summary["recorder"] = {{"states", f.states_recorded},
                         {"states_ignored", f.states_ignored},
                         {"impostor_samples", f.impostor_samples},
                         {"trajectories", f.trajectories_recorded},
                         {"rejected", f.rejected},
                         {"rejected_by_reason", f.recorder_rejected_by_reason}};
  summary["inbound"] = inboundTotals(agents);
  summary["stopped_by"] = f.stopped_by;
  if (f.px4) {  // the worst drone's tracking error (each drone's is in agents[i])
    double max = 0.0, p99 = 0.0;
    int measured = 0;  // drones that tracked a trajectory at all
    for (const auto& a : summary["agents"]) {
      if (!a.contains("tracking_error_m") || !a["tracking_error_m"].is_object() ||
          a["tracking_error_m"]["samples"].get<int>() == 0) {
        continue;
      }
      ++measured;
      max = std::max(max, a["tracking_error_m"]["max"].get<double>());
      p99 = std::max(p99, a["tracking_error_m"]["p99"].get<double>());
    }
    summary["vehicle"] = "px4";
    const double wall = std::max(f.wall_time_s, 1e-9);
    summary["px4_cpu_s"] = {{"mean_per_instance", mean(f.px4_cpu_s)},
                            {"mean_per_instance_per_wall_s", mean(f.px4_cpu_s) / wall},
                            {"xrce_agent_mean", mean(f.xrce_agent_cpu_s)},
                            {"xrce_agent_mean_per_wall_s", mean(f.xrce_agent_cpu_s) / wall}};
    summary["tracking_error_m"] =
        measured == 0 ? nlohmann::json(nullptr)
                      : nlohmann::json{{"max", max}, {"p99", p99}, {"note", "worst drone"}};
  }
  summary["dds_domain"] = f.domain;
  summary["security"] = f.security;
  summary["hosts"] = f.hosts;
  return summary;
}

}  // namespace swarmplan::apps
