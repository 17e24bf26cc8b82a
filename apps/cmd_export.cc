// swarmplan export RUN_DIR --format mcap [--out FILE.mcap]: the run as an MCAP file of Foxglove
// SceneUpdate messages (obstacles, drones, trajectories on the run's time axis). The C++ side
// writes the replay data (viz::loadReplayData) to a temporary JSON; viewer/export_mcap.mjs (Node,
// @mcap/core + @foxglove/schemas) writes the MCAP.
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "commands.h"
#include "output_dir.h"
#include "swarmplan/common/atomic_file.h"
#include "swarmplan/common/check.h"
#include "swarmplan/runtime/child_process.h"
#include "swarmplan/viz/replay_data.h"

#ifndef SWARMPLAN_VIEWER_DIR
#define SWARMPLAN_VIEWER_DIR ""
#endif
#ifndef SWARMPLAN_NODE_EXECUTABLE
#define SWARMPLAN_NODE_EXECUTABLE ""
#endif

namespace swarmplan::apps {
namespace {

namespace fs = std::filesystem;

struct ExportArgs {
  std::string run_dir;
  std::string format;
  std::string out;  // default RUN_DIR/replay.mcap
  double state_step_s = 0.1;
};

std::string envOr(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::string(v) : fallback;
}

/// $SWARMPLAN_NODE, else the node CMake found, else the first node on $PATH.
std::string findNode() {
  std::string node = envOr("SWARMPLAN_NODE", SWARMPLAN_NODE_EXECUTABLE);
  if (!node.empty() && fs::exists(node)) return node;
  const std::string path = envOr("PATH", "/usr/local/bin:/usr/bin:/bin");
  for (std::size_t start = 0; start <= path.size();) {
    const std::size_t end = std::min(path.find(':', start), path.size());
    const fs::path candidate = fs::path(path.substr(start, end - start)) / "node";
    if (end > start && fs::exists(candidate)) return candidate.string();
    start = end + 1;
  }
  throw std::runtime_error(
      "export needs Node.js (node), which was not found: run scripts/install-deps.sh, or set "
      "SWARMPLAN_NODE");
}

/// $SWARMPLAN_VIEWER_DIR, else the source tree's viewer/ (a compile definition).
fs::path findScript() {
  const fs::path dir = envOr("SWARMPLAN_VIEWER_DIR", SWARMPLAN_VIEWER_DIR);
  const fs::path script = dir / "export_mcap.mjs";
  if (dir.empty() || !fs::is_regular_file(script)) {
    throw std::runtime_error(fmt::format(
        "export needs viewer/export_mcap.mjs of the source tree, not found at '{}': set "
        "SWARMPLAN_VIEWER_DIR to the repository's viewer/ folder",
        script.string()));
  }
  if (!fs::is_directory(dir / "node_modules" / "@mcap" / "core")) {
    throw std::runtime_error(fmt::format(
        "{}: the npm packages are not installed: run scripts/install-deps.sh (npm ci in viewer/)",
        (dir / "node_modules").string()));
  }
  return script;
}

}  // namespace

Command addExportCommand(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Export a run of sim, launch or bench for other viewers: --format mcap writes an MCAP "
      "file for Foxglove (JSON messages, Foxglove schemas, on the run's time axis): "
      "foxglove.SceneUpdate on /obstacles, /drones and /trajectories (committed and new), "
      "foxglove.Log on /events. Needs Node.js and the npm packages of viewer/");
  cmd->add_option("run_dir", args->run_dir,
                  "Run directory (summary.json, states.csv, trajectories.jsonl, map.json)")
      ->required();
  cmd->add_option("--format", args->format, "Output format")
      ->required()
      ->check(CLI::IsMember({"mcap"}));
  cmd->add_option("--out", args->out, "Output file (default: RUN_DIR/replay.mcap)");
  cmd->add_option("--state-step-s", args->state_step_s,
                  "One /drones scene update every this many s")
      ->check(FiniteRange(0.01, 1.0))
      ->capture_default_str();
  return [cmd, args]() {
    if (!cmd->parsed()) return -1;
    viz::ReplayOptions options;
    options.state_step_s = args->state_step_s;
    const nlohmann::json data = viz::loadReplayData(args->run_dir, options);
    const std::string node = findNode();
    const fs::path script = findScript();
    const std::string out = args->out.empty() ? args->run_dir + "/replay.mcap" : args->out;
    const fs::path parent = fs::path(out).parent_path();
    if (!parent.empty()) makeOutputDir(parent.string());
    // Node reads the data from one temporary file and writes the MCAP to another; the MCAP is
    // renamed into place only when node succeeded (README "Bad input and outputs").
    const std::string tmp = temporaryPathBeside(out + ".replay.json");
    const std::string tmp_out = temporaryPathBeside(out);
    writeFileAtomically(tmp, data.dump());
    runtime::ChildProcess child(node, {script.string(), tmp, tmp_out});
    while (!child.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    fs::remove(tmp);
    const runtime::ChildExit& e = *child.exit();
    if (e.exit_code != 0) {
      std::error_code ec;
      fs::remove(tmp_out, ec);
      throw std::runtime_error(
          fmt::format("{} {} failed: {}", node, script.string(), e.describe()));
    }
    renameOver(tmp_out, out);
    fmt::print("export: {} drones, {} obstacles -> {} ({:.1f} MB)\n",
               data["run"]["num_agents"].get<int>(), data["obstacles"].size(), out,
               static_cast<double>(fs::file_size(out)) / 1e6);
    return 0;
  };
}

}  // namespace swarmplan::apps
