// swarmplan view RUN_DIR [--out FILE.html]: one self-contained HTML page replaying the run in 3D.
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>

#include "commands.h"
#include "output_dir.h"
#include "replay_script.h"
#include "swarmplan/common/atomic_file.h"
#include "swarmplan/viz/replay_data.h"
#include "swarmplan/viz/replay_page.h"

namespace swarmplan::apps {
namespace {

struct ViewArgs {
  std::string run_dir;
  std::string out;  // default RUN_DIR/view.html
  double state_step_s = 0.05;
  double trajectory_step_s = 0.1;
};

}  // namespace

Command addViewCommand(CLI::App& app) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Write one self-contained HTML page (no network needed to open it) that replays a run of "
      "sim, launch or bench in 3D: obstacles, drones with trails, every drone's committed and new "
      "trajectories as known at each instant, a timeline of events (delay check failures, "
      "brakes, give-ways, collisions, closest approach); time slider, play/pause, speed, orbit "
      "camera, click a drone for its state and counters");
  cmd->add_option("run_dir", args->run_dir,
                  "Run directory (summary.json, states.csv, trajectories.jsonl, map.json)")
      ->required();
  cmd->add_option("--out", args->out, "Output HTML file (default: RUN_DIR/view.html)");
  cmd->add_option("--state-step-s", args->state_step_s, "Keep the drones' states every this many s")
      ->check(FiniteRange(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--trajectory-step-s", args->trajectory_step_s,
                  "Sample each published trajectory every this many s")
      ->check(FiniteRange(0.01, 1.0))
      ->capture_default_str();
  return [cmd, args]() {
    if (!cmd->parsed()) return -1;
    viz::ReplayOptions options;
    options.state_step_s = args->state_step_s;
    options.trajectory_step_s = args->trajectory_step_s;
    const nlohmann::json data = viz::loadReplayData(args->run_dir, options);
    const std::string out = args->out.empty() ? args->run_dir + "/view.html" : args->out;
    const std::filesystem::path parent = std::filesystem::path(out).parent_path();
    if (!parent.empty()) makeOutputDir(parent.string());
    writeFileAtomically(out, viz::replayPageHtml(data, replayScript()));
    fmt::print("view: {} drones, {} obstacles, {} events, t = {:.2f}..{:.2f} s -> {} ({:.1f} MB)\n",
               data["run"]["num_agents"].get<int>(), data["obstacles"].size(),
               data["events"].size(), data["run"]["t_start"].get<double>(),
               data["run"]["t_end"].get<double>(), out,
               static_cast<double>(std::filesystem::file_size(out)) / 1e6);
    return 0;
  };
}

}  // namespace swarmplan::apps
