#include "swarmplan/bench/runner.h"

#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "swarmplan/bench/progress.h"
#include "swarmplan/common/atomic_file.h"
#include "swarmplan/run/overrides.h"
#include "swarmplan/run/scenario_run.h"

namespace swarmplan::bench {
namespace {

namespace fs = std::filesystem;

double nowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string runLabel(const Suite& suite, const RunSpec& r) {
  return fmt::format("{} {} {} {}ms{} trial {}", suite.name, r.scenario, swarm::toString(r.mode),
                     delayLabel(r.delay_ms),
                     r.perception ? (*r.perception ? " perception on" : " perception off") : "",
                     r.trial);
}

/// "ok", or "ok [collision, obstacle collision, not all at goal]" from a run's summary.
std::string runStatus(const std::string& run_dir) {
  std::ifstream in(run_dir + "/summary.json");
  const auto j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return "FAILED: unreadable summary.json";
  std::string flags;
  const auto flag = [&flags](bool good, const char* what) {
    if (!good) flags += (flags.empty() ? "" : ", ") + std::string(what);
  };
  flag(j.value("collision_free", true), "collision");
  flag(j.value("obstacle_collision_free", true), "obstacle collision");
  flag(j.value("all_reached_goal", true), "not all at goal");
  return flags.empty() ? "ok" : fmt::format("ok [{}]", flags);
}

std::string readError(const std::string& run_dir) {
  std::ifstream in(run_dir + "/error.txt");
  std::string line;
  std::getline(in, line);
  return line.empty() ? "worker exited abnormally" : line;
}

}  // namespace

bool runCompleted(const std::string& run_dir) {
  std::ifstream in(run_dir + "/summary.json");
  if (!in) return false;
  const auto j = nlohmann::json::parse(in, nullptr, false);
  return !j.is_discarded() && j.is_object();
}

int defaultRunThreads(int jobs) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  return std::max(1, static_cast<int>(cores) / std::max(1, jobs));
}

void runOne(const Suite& suite, const config::Scenario& base, const RunSpec& spec, int jobs,
            int threads) {
  config::Scenario s = base;
  run::applyOverrides(s, spec.overrides);
  fs::create_directories(spec.run_dir);
  run::RunOptions ro;
  ro.out_dir = spec.run_dir;
  ro.write_states = spec.full_outputs;
  ro.write_trajectories = spec.full_outputs;
  ro.write_picture = spec.full_outputs;
  ro.write_summary = false;  // written below, with the bench block
  ro.threads = threads;
  run::RunOutcome out = run::runSimulation(s, ro);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  out.summary["bench"] = {{"suite", suite.name},
                          {"suite_file", suite.source_file},
                          {"trial", spec.trial},
                          {"overrides", run::toJson(spec.overrides)},
                          {"peak_rss_kb", ru.ru_maxrss},
                          {"peak_rss_scope", "worker process (one run)"},
                          {"jobs", jobs},
                          {"threads", threads},
                          {"hardware_threads", std::thread::hardware_concurrency()}};
  // Atomically, last: summary.json is the completion marker.
  writeFileAtomically(spec.run_dir + "/summary.json", out.summary.dump(2) + "\n");
}

RunnerReport runGrid(const Suite& suite, const std::vector<config::Scenario>& scenarios,
                     const std::vector<RunSpec>& runs, const RunnerOptions& options) {
  const double start = nowS();
  RunnerReport rep;
  rep.total = static_cast<int>(runs.size());
  std::vector<const RunSpec*> pending;
  for (const auto& r : runs) {
    if (runCompleted(r.run_dir)) {
      ++rep.skipped;
    } else {
      pending.push_back(&r);
    }
  }
  if (!options.quiet && rep.skipped > 0) {
    fmt::print(stderr, "{} of {} runs already on disk: skipped (still aggregated)\n", rep.skipped,
               rep.total);
  }
  std::FILE* out = options.quiet ? nullptr : stderr;
  std::unique_ptr<ProgressReporter> progress;
  if (out != nullptr) {
    progress =
        std::make_unique<ProgressReporter>(out, rep.total, rep.skipped, options.progress_bar);
  }
  const int jobs = std::max(1, options.jobs);
  struct Running {
    const RunSpec* spec;
    double start_s;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  while (next < pending.size() || !running.empty()) {
    while (next < pending.size() && static_cast<int>(running.size()) < jobs) {
      const RunSpec* spec = pending[next++];
      // A partial directory from an interrupted run is flown again from scratch.
      std::error_code ec;
      fs::remove_all(spec->run_dir, ec);
      fs::create_directories(spec->run_dir);
      std::fflush(stdout);
      std::fflush(stderr);
      const pid_t parent = getpid();
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("fork failed: cannot start a benchmark worker");
      if (pid == 0) {
        // A worker dies with its bench (no orphan keeps writing into DIR/runs); its partial run
        // directory holds only hidden temporaries and is flown again on resume.
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent) _exit(1);
        int rc = 0;
        try {
          runOne(suite, scenarios.at(spec->scenario_index), *spec, jobs,
                 std::max(1, options.threads));
        } catch (const std::exception& e) {
          try {
            writeFileAtomically(spec->run_dir + "/error.txt", std::string(e.what()) + "\n");
          } catch (const IoError& w) {
            std::fprintf(stderr, "%s\n%s\n", e.what(), w.what());
          }
          rc = 1;
        }
        std::fflush(stdout);
        std::fflush(stderr);
        _exit(rc);
      }
      running[pid] = {spec, nowS()};
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error("waitpid failed while waiting for benchmark workers");
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const RunSpec& spec = *it->second.spec;
    const double wall = nowS() - it->second.start_s;
    running.erase(it);
    std::string st;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && runCompleted(spec.run_dir)) {
      ++rep.ran;
      st = runStatus(spec.run_dir);
    } else {
      ++rep.failed;
      st = WIFSIGNALED(status) ? fmt::format("FAILED: worker killed by signal {}", WTERMSIG(status))
                               : "FAILED: " + readError(spec.run_dir);
    }
    if (progress) progress->finished(runLabel(suite, spec), st, wall);
  }
  if (progress) progress->close();
  rep.wall_s = nowS() - start;
  return rep;
}

}  // namespace swarmplan::bench
