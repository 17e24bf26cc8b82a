#include "swarmplan/bench/results.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "swarmplan/common/atomic_file.h"
#include "swarmplan/swarm/delay_mode.h"

namespace swarmplan::bench {
namespace {

namespace fs = std::filesystem;

double numberOr(const nlohmann::json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

/// The trial index from the summary's bench block, else from the trial_<i> directory name.
int trialOf(const nlohmann::json& j, const fs::path& dir) {
  if (j.contains("bench") && j["bench"].contains("trial")) return j["bench"]["trial"].get<int>();
  const std::string name = dir.filename().string();
  if (name.rfind("trial_", 0) == 0) return std::stoi(name.substr(6));
  return 0;
}

RunRecord recordFrom(const nlohmann::json& j, const fs::path& dir, const fs::path& root) {
  RunRecord r;
  r.scenario = j.value("scenario", std::string());
  r.mode = j.value("mode", std::string());
  const bool perceived = j.contains("perception") && j["perception"].is_object() &&
                         j["perception"].value("enabled", false);
  r.perception = perceived ? "on" : "off";
  r.delay_ms = numberOr(j, "delay_ms", 0.0);
  r.delta_dc_ms = numberOr(j, "delta_dc_ms", 0.0);
  r.trial = trialOf(j, dir);
  r.seed = j.value("seed", std::uint64_t{0});
  r.map_seed = j.value("map_seed", std::uint64_t{0});
  r.num_agents = j.value("num_agents", 0);
  r.collision_free = j.value("collision_free", false);
  r.obstacle_collision_free = j.value("obstacle_collision_free", false);
  r.all_reached_goal = j.value("all_reached_goal", false);
  r.mean_travel_time_s = numberOr(j, "mean_travel_time_s", 0.0);
  r.mean_stops = numberOr(j, "mean_stops", 0.0);
  if (j.contains("compute_ms")) {
    r.compute_ms_median = numberOr(j["compute_ms"], "median", 0.0);
    r.compute_ms_p99 = numberOr(j["compute_ms"], "p99", 0.0);
  }
  if (j.contains("min_inter_agent_distance_m") && j["min_inter_agent_distance_m"].is_number()) {
    r.min_inter_agent_distance_m = j["min_inter_agent_distance_m"].get<double>();
  }
  if (j.contains("agents")) {
    for (const auto& a : j["agents"]) {
      r.delay_check_failures += a.value("delay_check_failures", 0L);
      r.replans += a.value("replans", 0L);
      r.plan_failures += a.value("plan_failures", 0L);
      r.waiting_plans += a.value("waiting_plans", 0L);
      if (a.contains("cpu_ms") && a["cpu_ms"].is_object()) {
        r.planning_cpu_s += numberOr(a["cpu_ms"], "planning", 0.0) * 1e-3;
        r.delay_check_cpu_ms += numberOr(a["cpu_ms"], "delay_check", 0.0);
        r.delay_check_tests += a["cpu_ms"].value("delay_check_tests", 0L);
      }
    }
  }
  r.sim_time_s = numberOr(j, "sim_time_s", 0.0);
  r.wall_time_s = numberOr(j, "wall_time_s", 0.0);
  r.real_time_factor = numberOr(j, "real_time_factor", 0.0);
  r.threads =
      j.contains("threads") && j["threads"].is_number_integer() ? j["threads"].get<int>() : 0;
  if (j.contains("bench") && j["bench"].contains("peak_rss_kb")) {
    r.peak_rss_mb = j["bench"]["peak_rss_kb"].get<double>() / 1024.0;
  }
  r.compute_model = j.value("compute_model", std::string());
  r.git_commit = j.value("git_commit", std::string());
  r.run_dir = fs::relative(dir, root).string();
  return r;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

int modeRank(const std::string& mode) {
  const auto m = parseEnum<swarm::DelayMode>(mode);
  return m ? enumIndex(*m) : static_cast<int>(EnumNames<swarm::DelayMode>::table.size());
}

std::vector<RunRecord> collectRuns(const std::string& out_dir) {
  std::vector<RunRecord> records;
  const fs::path root(out_dir);
  const fs::path runs = root / "runs";
  if (!fs::exists(runs)) return records;
  for (const auto& e : fs::recursive_directory_iterator(runs)) {
    if (!e.is_regular_file() || e.path().filename() != "summary.json") continue;
    std::ifstream in(e.path());
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      fmt::print(stderr, "warning: {} is not valid JSON; run left out\n", e.path().string());
      continue;
    }
    records.push_back(recordFrom(j, e.path().parent_path(), root));
  }
  std::sort(records.begin(), records.end(), [](const RunRecord& a, const RunRecord& b) {
    return std::make_tuple(a.scenario, a.delay_ms, modeRank(a.mode), a.mode, a.perception,
                           a.trial) <
           std::make_tuple(b.scenario, b.delay_ms, modeRank(b.mode), b.mode, b.perception, b.trial);
  });
  return records;
}

std::vector<FailedRun> collectFailedRuns(const std::string& out_dir) {
  std::vector<FailedRun> failed;
  const fs::path root(out_dir);
  const fs::path runs = root / "runs";
  if (!fs::exists(runs)) return failed;
  for (const auto& e : fs::recursive_directory_iterator(runs)) {
    if (!e.is_directory()) continue;
    bool leaf = true;
    for (const auto& c : fs::directory_iterator(e.path())) leaf = leaf && !c.is_directory();
    if (!leaf || fs::exists(e.path() / "summary.json")) continue;
    FailedRun f;
    f.run_dir = fs::relative(e.path(), root).string();
    std::ifstream in(e.path() / "error.txt");
    std::getline(in, f.reason);
    if (f.reason.empty()) {
      f.reason = "no summary.json and no error.txt: the worker died or the run was interrupted";
    }
    failed.push_back(std::move(f));
  }
  std::sort(failed.begin(), failed.end(),
            [](const FailedRun& a, const FailedRun& b) { return a.run_dir < b.run_dir; });
  return failed;
}

void writeResultsCsv(const std::string& path, const std::vector<RunRecord>& records) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "scenario,mode,perception,delay_ms,delta_dc_ms,trial,seed,map_seed,num_agents,collision_"
         "free,"
         "obstacle_collision_free,all_reached_goal,mean_travel_time_s,mean_stops,"
         "compute_ms_median,compute_ms_p99,min_inter_agent_distance_m,delay_check_failures,"
         "replans,plan_failures,waiting_plans,planning_cpu_s,delay_check_cpu_ms,delay_check_tests,sim_time_s,wall_time_s,real_time_factor,threads,peak_rss_mb,compute_model,"
         "git_commit,run_dir\n";
  for (const auto& r : records) {
    out << fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{},{},{},{},{},{:.4f},{:.4f},{},"
        "{:.3f},{:.3f},{:.3f},{},{},{},{},{}\n",
        csvField(r.scenario), r.mode, r.perception, r.delay_ms, r.delta_dc_ms, r.trial, r.seed,
        r.map_seed, r.num_agents, r.collision_free ? 1 : 0, r.obstacle_collision_free ? 1 : 0,
        r.all_reached_goal ? 1 : 0, r.mean_travel_time_s, r.mean_stops, r.compute_ms_median,
        r.compute_ms_p99,
        r.min_inter_agent_distance_m ? fmt::format("{:.4f}", *r.min_inter_agent_distance_m) : "",
        r.delay_check_failures, r.replans, r.plan_failures, r.waiting_plans, r.planning_cpu_s, r.delay_check_cpu_ms,
        r.delay_check_tests, r.sim_time_s, r.wall_time_s, r.real_time_factor,
        r.threads > 0 ? std::to_string(r.threads) : std::string(),
        r.peak_rss_mb ? fmt::format("{:.1f}", *r.peak_rss_mb) : "", r.compute_model, r.git_commit,
        csvField(r.run_dir));
  }
  file.commit();
}

}  // namespace swarmplan::bench
