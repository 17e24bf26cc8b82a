// swarmplan map SCENARIO.yaml --out DIR: build the scenario's world, write map.json and map.png.
#include <fmt/format.h>

#include <memory>
#include <string>

#include "commands.h"
#include "output_dir.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/map/map_json.h"
#include "swarmplan/viz/top_view.h"

namespace swarmplan::apps {
namespace {

struct MapArgs {
  std::string scenario;
  std::string out = "out/map";
  double px_per_m = 25.0;
};

void drawScenario(viz::TopView& view, const config::Scenario& s) {
  view.drawObstacles(s.world);
  for (const auto& a : s.agents) {
    const viz::Rgb c = viz::agentColor(a.id);
    view.drawStart(a.start, c, std::to_string(a.id));
    view.drawGoal(a.goal, c);
  }
  view.drawScaleBar();
}

}  // namespace

Command addMapCommand(CLI::App& app) {
  auto args = std::make_shared<MapArgs>();
  CLI::App* cmd = app.add_subcommand(
      "map",
      "Build a scenario's world (seeded forest + explicit obstacles); write DIR/map.json "
      "and DIR/map.png (top view with obstacles, starts as dots, goals as crosses, scale bar)");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file (configs/scenarios/*.yaml)")
      ->required();
  cmd->add_option("--out", args->out, "Output directory (created if missing)")
      ->capture_default_str();
  cmd->add_option("--px-per-m", args->px_per_m, "Picture scale in pixels per metre")
      ->check(FiniteRange(1.0, 200.0))
      ->capture_default_str();
  return [cmd, args]() {
    if (!cmd->parsed()) return -1;
    const config::Scenario s = config::loadScenario(args->scenario);
    makeOutputDir(args->out);
    nlohmann::json j = map::toJson(s.world);
    writeJson(args->out, "map.json", j);
    viz::TopView view(s.world.bounds, args->px_per_m);
    drawScenario(view, s);
    view.drawTitle(fmt::format("{}: {} obstacles, {} agents, seed {}", s.name,
                               s.world.obstacles.size(), s.agents.size(),
                               s.map.generator ? s.map.generator->seed : 0));
    view.save(args->out + "/map.png");
    nlohmann::json info = runInfo("map", args->scenario);
    info["scenario"] = s.name;
    info["map_seed"] = s.map.generator ? s.map.generator->seed : 0;
    writeJson(args->out, "run.json", info);
    fmt::print("map: {} obstacles, {} agents -> {}/map.json, {}/map.png\n",
               s.world.obstacles.size(), s.agents.size(), args->out, args->out);
    return 0;
  };
}

}  // namespace swarmplan::apps
