// swarmplan bench SUITE.yaml --out DIR [--trials N] [--jobs J] [--threads T]; swarmplan bench
// --aggregate-only
// DIR
#include <algorithm>
#include <fmt/format.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "commands.h"
#include "output_dir.h"
#include "swarmplan/bench/grid.h"
#include "swarmplan/bench/progress.h"
#include "swarmplan/bench/report.h"
#include "swarmplan/bench/runner.h"
#include "swarmplan/bench/suite.h"
#include "swarmplan/common/atomic_file.h"
#include "swarmplan/common/check.h"
#include "swarmplan/common/safe_path.h"
#include "swarmplan/config/scenario_loader.h"

namespace swarmplan::apps {
namespace {

namespace fs = std::filesystem;

struct BenchArgs {
  std::string suite;
  std::string out;
  std::string aggregate_only;
  int trials = 0;
  int jobs = 0;
  int threads = 0;
  bool no_bar = false;
  bool quiet = false;
};

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The suite name recorded in DIR/suite.yaml, else the directory name.
std::string titleFor(const std::string& dir) {
  const fs::path copy = fs::path(dir) / "suite.yaml";
  if (fs::exists(copy)) {
    try {
      const YAML::Node n = YAML::LoadFile(copy.string());
      if (n["name"]) return "Benchmark " + n["name"].as<std::string>();
    } catch (const YAML::Exception&) {
      // Fall through to the directory name: the copy is a record, not an input here.
    }
  }
  return "Benchmark " + fs::path(dir).lexically_normal().filename().string();
}

void printReport(const bench::ReportFiles& f) {
  fmt::print("aggregated {} runs in {} cells\n  wrote {}\n  wrote {}\n", f.runs, f.cells,
             f.results_csv, f.table_md);
  for (const auto& p : f.plots) fmt::print("  wrote {}\n", p);
}

int runBench(const BenchArgs& a) {
  const bench::Suite suite = bench::loadSuite(a.suite);
  const std::vector<config::Scenario> scenarios = bench::loadScenarios(suite);
  const std::string out = a.out.empty() ? "out/bench/" + safePathComponent(suite.name) : a.out;
  const std::vector<bench::RunSpec> runs = bench::expandGrid(suite, scenarios, out, a.trials);
  makeOutputDir(out);

  // Records: the suite as given, the scenarios it names, and this invocation.
  const std::string suite_copy = (fs::path(out) / "suite.yaml").string();
  const std::string text = readFile(a.suite);
  if (fs::exists(suite_copy) && readFile(suite_copy) != text && !a.quiet) {
    fmt::print(stderr,
               "note: {} differs from {}; replacing it (runs already on disk are kept and "
               "aggregated)\n",
               suite_copy, a.suite);
  }
  writeFileAtomically(suite_copy, text);
  makeOutputDir((fs::path(out) / "scenarios").string());
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    std::string copy = readFile(suite.entries[i].file);
    for (const std::string& setting : suite.entries[i].set) {
      copy += fmt::format("\n# suite entry setting, applied after loading: {}", setting);
    }
    writeFileAtomically(
        (fs::path(out) / "scenarios" / (safePathComponent(scenarios[i].name) + ".yaml")).string(),
        copy);
  }
  const int jobs = a.jobs > 0 ? a.jobs : std::max(1u, std::thread::hardware_concurrency());
  const int threads = a.threads > 0 ? a.threads : bench::defaultRunThreads(jobs);
  nlohmann::json info = runInfo("bench", a.suite);
  info["suite"] = suite.name;
  info["scenario_files"] = nlohmann::json::array();
  for (const auto& e : suite.entries) info["scenario_files"].push_back(e.file);
  info["trials"] = a.trials > 0 ? a.trials : suite.trials;
  info["jobs"] = jobs;
  info["threads_per_run"] = threads;
  info["runs"] = runs.size();
  writeJson(out, "bench.json", info);

  if (!a.quiet) {
    const bool own_axes =
        std::any_of(suite.entries.begin(), suite.entries.end(), [](const bench::SuiteEntry& e) {
          return !e.modes.empty() || !e.delays_ms.empty() || e.trials.has_value();
        });
    const std::string perception =
        suite.perception.empty() ? "" : fmt::format(" x {} perception", suite.perception.size());
    const std::string grid =
        own_axes ? fmt::format("{} scenarios (some with their own modes, delays or trials) x {} delays{}",
                               scenarios.size(), suite.delays_ms.size(), perception)
                 : fmt::format("{} scenarios x {} modes x {} delays{} x {} trials",
                               scenarios.size(), suite.modes.size(), suite.delays_ms.size(),
                               perception, info["trials"].get<int>());
    fmt::print("bench {}: {} = {} runs, {} jobs x {} threads, compute model {} -> {}\n",
               suite.name, grid, runs.size(), jobs, threads, config::toString(suite.compute), out);
    std::fflush(stdout);
  }
  bench::RunnerOptions ro;
  ro.out_dir = out;
  ro.jobs = jobs;
  ro.threads = threads;
  ro.progress_bar = !a.no_bar && isatty(STDERR_FILENO) == 1;
  ro.quiet = a.quiet;
  const bench::RunnerReport rep = bench::runGrid(suite, scenarios, runs, ro);
  if (!a.quiet) {
    fmt::print("flew {} runs, skipped {} already done, {} failed, in {}\n", rep.ran, rep.skipped,
               rep.failed, bench::formatDuration(rep.wall_s));
  }
  const bench::ReportFiles f = bench::writeReport(out, "Benchmark " + suite.name);
  if (!a.quiet) printReport(f);
  if (rep.failed > 0) {
    fmt::print(stderr, "error: {} runs failed (see error.txt in their run directories)\n",
               rep.failed);
    return 1;
  }
  return 0;
}

}  // namespace

Command addBenchCommand(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "Run a benchmark suite: every scenario x mode x delay [x perception] x trial of SUITE.yaml "
      "is flown in "
      "its own run directory "
      "DIR/runs/<scenario>/<mode>/delay_<X>ms/[perception_<on|off>/]trial_<i>/ (summary.json; "
      "states.csv, trajectories.jsonl and flight.png for the sampled runs). Runs whose "
      "summary.json exists are skipped, so an interrupted benchmark resumes. Afterwards "
      "DIR/results.csv (one row per run), DIR/table.md (per scenario, delay and mode: "
      "collision-free % with 95% Wilson interval, stops and travel time with 95% t intervals, "
      "compute time) and DIR/plots/*.png are rebuilt from every summary.json on disk. Trial i "
      "flies simulation seed i and, with vary_map_seed, forest seed (scenario seed + i)");
  cmd->add_option("suite", a->suite, "Suite YAML file (configs/bench/*.yaml)");
  cmd->add_option("--out", a->out, "Benchmark directory (default: out/bench/<suite name>)");
  cmd->add_option(
         "--trials", a->trials,
         "Trials per (scenario, mode, delay[, perception]) cell, overriding the suite's 'trials'")
      ->check(FiniteRange(1, 100000));
  cmd->add_option("--jobs,-j", a->jobs,
                  "Runs flown at once, each in its own worker process (default: the number of "
                  "cores). With compute: measured the CPU time of each plan call is charged, so "
                  "runs sharing the cores do not lengthen each other's charged planning time, "
                  "but they still share caches and memory bandwidth; use --jobs 1 for "
                  "undisturbed timing")
      ->check(FiniteRange(1, 1024));
  cmd->add_option("--threads", a->threads,
                  "Threads per run (swarmplan sim --threads): default max(1, cores / jobs), so "
                  "jobs x threads fills the cores once (--jobs 1: every core for one run at a "
                  "time; the default --jobs = cores: 1 thread per run). Results do not depend on "
                  "it, only the wall time does")
      ->check(FiniteRange(1, 1024));
  cmd->add_option("--aggregate-only", a->aggregate_only,
                  "Fly nothing: rebuild DIR/results.csv, table.md and plots from the run "
                  "directories under DIR/runs");
  cmd->add_flag("--no-progress-bar", a->no_bar,
                "Print one line per finished run even when stderr is a terminal (default: a "
                "progress bar with ETA on a terminal, lines otherwise)");
  cmd->add_flag("--quiet", a->quiet, "Only print errors");
  return [cmd, a]() {
    if (!cmd->parsed()) return -1;
    if (!a->aggregate_only.empty()) {
      if (!a->suite.empty()) {
        throw UsageError("--aggregate-only DIR takes no suite file (it aggregates DIR/runs)");
      }
      if (!fs::is_directory(a->aggregate_only)) {
        throw UsageError(fmt::format("--aggregate-only: {} is not a directory", a->aggregate_only));
      }
      const bench::ReportFiles f =
          bench::writeReport(a->aggregate_only, titleFor(a->aggregate_only));
      if (!a->quiet) printReport(f);
      return 0;
    }
    if (a->suite.empty()) {
      throw UsageError("bench needs a SUITE.yaml file (or --aggregate-only DIR)");
    }
    return runBench(*a);
  };
}

}  // namespace swarmplan::apps
