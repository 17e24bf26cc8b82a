#include "swarmplan/bench/plots.h"

#include <fmt/format.h>

#include <array>
#include <cctype>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <tuple>

#include "swarmplan/bench/results.h"
#include "swarmplan/common/safe_path.h"
#include "swarmplan/swarm/delay_mode.h"
#include "swarmplan/viz/chart.h"

namespace swarmplan::bench {
namespace {

/// Colour of a delay mode, by its place in the mode name table (grey for unknown names).
viz::Rgb modeColor(const std::string& mode) {
  static constexpr std::array<viz::Rgb, 3> kColors{
      viz::Rgb{0.84, 0.15, 0.16}, viz::Rgb{0.12, 0.47, 0.71}, viz::Rgb{0.17, 0.63, 0.17}};
  const auto m = parseEnum<swarm::DelayMode>(mode);
  const auto i = m ? static_cast<std::size_t>(enumIndex(*m)) : kColors.size();
  return i < kColors.size() ? kColors[i] : viz::Rgb{0.5, 0.5, 0.5};
}

/// A scenario named "SCENE@VARIANT" (e.g. generated delay-check variants of one scene) is drawn
/// in SCENE's plots, one series per variant and mode.
std::pair<std::string, std::string> sceneAndVariant(const std::string& scenario) {
  const auto at = scenario.find('@');
  if (at == std::string::npos) return {scenario, ""};
  return {scenario.substr(0, at), scenario.substr(at + 1)};
}

/// The mode's colour (a variant's: its place among the scene's variants), darker for the runs
/// with perception on.
viz::Rgb cellColor(const CellAggregate& c, int variant_index) {
  static constexpr std::array<viz::Rgb, 8> kVariantColors{
      viz::Rgb{0.84, 0.15, 0.16}, viz::Rgb{0.12, 0.47, 0.71}, viz::Rgb{0.17, 0.63, 0.17},
      viz::Rgb{1.00, 0.50, 0.05}, viz::Rgb{0.58, 0.40, 0.74}, viz::Rgb{0.55, 0.34, 0.29},
      viz::Rgb{0.89, 0.47, 0.76}, viz::Rgb{0.09, 0.75, 0.81}};
  viz::Rgb col =
      variant_index < 0
          ? modeColor(c.mode)
          : kVariantColors[static_cast<std::size_t>(variant_index) % kVariantColors.size()];
  if (c.perception == "on") col = {0.55 * col.r, 0.55 * col.g, 0.55 * col.b};
  return col;
}

/// "cdd", "VARIANT cdd", and " perception" after it for the runs with perception on.
std::string cellLabel(const CellAggregate& c) {
  const std::string variant = sceneAndVariant(c.scenario).second;
  const std::string mode = variant.empty() ? c.mode : variant + " " + c.mode;
  return c.perception == "on" ? mode + " perception" : mode;
}

/// Index of each (variant, mode) of one scene's cells, in variant-name then mode order, for the
/// colours; -1 for the cells of a plain scenario (coloured by mode).
std::map<std::pair<std::string, int>, int> variantIndex(
    const std::vector<const CellAggregate*>& cells) {
  std::map<std::pair<std::string, int>, int> index;
  for (const CellAggregate* c : cells) {
    const std::string v = sceneAndVariant(c->scenario).second;
    if (!v.empty()) index.emplace(std::make_pair(v, modeRank(c->mode)), 0);
  }
  int i = 0;
  for (auto& [key, k] : index) k = i++;
  return index;
}

int variantOf(const std::map<std::pair<std::string, int>, int>& index, const CellAggregate& c) {
  const auto it = index.find({sceneAndVariant(c.scenario).second, modeRank(c.mode)});
  return it == index.end() ? -1 : it->second;
}

using Metric = std::function<Interval(const CellAggregate&)>;

/// One series per (variant, mode, perception) of the cells: metric against x (delay, or drone
/// count), points in x order.
std::vector<viz::Series> seriesAgainst(const std::vector<const CellAggregate*>& cells,
                                       const Metric& metric,
                                       const std::function<double(const CellAggregate&)>& x) {
  const auto variants = variantIndex(cells);
  std::map<std::tuple<int, int, std::string, std::string>, std::vector<const CellAggregate*>>
      by_mode;
  for (const CellAggregate* c : cells) {
    by_mode[{variantOf(variants, *c), modeRank(c->mode), c->mode, c->perception}].push_back(c);
  }
  std::vector<viz::Series> out;
  for (auto& [key, points] : by_mode) {
    std::stable_sort(points.begin(), points.end(),
                     [&](const auto* a, const auto* b) { return x(*a) < x(*b); });
    viz::Series s;
    s.label = cellLabel(*points.front());
    s.color = cellColor(*points.front(), std::get<0>(key));
    for (const CellAggregate* c : points) {
      const Interval i = metric(*c);
      s.x.push_back(x(*c));
      s.y.push_back(i.estimate);
      s.lo.push_back(i.lo);
      s.hi.push_back(i.hi);
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<viz::Series> seriesByMode(const std::vector<const CellAggregate*>& cells,
                                      const Metric& metric) {
  return seriesAgainst(cells, metric, [](const CellAggregate& c) { return c.delay_ms; });
}

std::vector<viz::Series> seriesByDrones(const std::vector<const CellAggregate*>& cells,
                                        const Metric& metric) {
  return seriesAgainst(cells, metric, [](const CellAggregate& c) { return c.num_agents; });
}

/// One family's by-drones plots (none when it has a single drone count).
std::vector<std::string> plotsOfFamily(const std::string& plot_dir, const std::string& family,
                                       const std::vector<const CellAggregate*>& cells) {
  std::map<double, std::vector<const CellAggregate*>> by_delay;
  std::set<int> sizes;
  for (const CellAggregate* c : cells) {
    by_delay[c->delay_ms].push_back(c);
    sizes.insert(c->num_agents);
  }
  std::vector<std::string> files;
  if (sizes.size() < 2) return files;
  std::set<std::string> scenes;
  for (const CellAggregate* c : cells) scenes.insert(sceneAndVariant(c->scenario).first);
  std::string scene_list;
  for (const auto& n : scenes) scene_list += (scene_list.empty() ? "" : ", ") + n;
  for (const auto& entry : by_delay) {
    const double delay = entry.first;  // not a structured binding: clang cannot capture those
    const auto& sc = entry.second;
    viz::ChartOptions o;
    o.x_label = "drones";
    const auto save = [&](const std::string& what, const std::string& title,
                          const std::string& y_label, const Metric& metric) {
      const std::string file =
          (std::filesystem::path(plot_dir) /
           fmt::format("by_drones_{}_{}_{:g}ms.png", safePathComponent(family), what, delay))
              .string();
      o.title = fmt::format("{} at {:g} ms (mean, 95% t interval; {})", title, delay, scene_list);
      o.y_label = y_label;
      viz::saveLineChart(file, o, seriesByDrones(sc, metric));
      files.push_back(file);
    };
    save("delay_check_failures", "failed delay checks per run", "failed delay checks per run",
         [](const auto& c) { return c.delay_check_failures; });
    save("stops", "stops per drone", "stops per drone", [](const auto& c) { return c.stops; });
    save("travel_time", "travel time", "mean travel time (s)",
         [](const auto& c) { return c.travel_time_s; });
    save("planning_cpu", "measured planning CPU per drone and run", "planning CPU per drone (s)",
         [](const auto& c) {
           const double n = std::max(1, c.num_agents);
           const Interval i = c.planning_cpu_s;
           return Interval{i.estimate / n, i.lo / n, i.hi / n};
         });
  }
  return files;
}

/// The family of a scene: its name without the trailing drone count ("live_circle20" ->
/// "live_circle", "scale_32" -> "scale"). Scenes of one family differ only in size, so they
/// share a drone-count axis; other scenes do not.
std::string sceneFamily(const std::string& scene) {
  std::size_t end = scene.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(scene[end - 1])) != 0) --end;
  while (end > 0 && (scene[end - 1] == '_' || scene[end - 1] == '-')) --end;
  return end == 0 ? scene : scene.substr(0, end);
}

/// For each scene family with cells of two or more drone counts: failed delay checks, stops,
/// travel time and planning CPU per drone against the drone count, one file per family, delay
/// and metric (by_drones_FAMILY_*.png). A scene's variants ("SCENE@VARIANT") are series.
std::vector<std::string> plotsAgainstDroneCount(const std::string& plot_dir,
                                                const std::vector<CellAggregate>& cells) {
  std::map<std::string, std::vector<const CellAggregate*>> by_family;
  for (const auto& c : cells)
    by_family[sceneFamily(sceneAndVariant(c.scenario).first)].push_back(&c);
  std::vector<std::string> files;
  for (const auto& family_entry : by_family) {
    const std::string& family = family_entry.first;
    const auto family_files = plotsOfFamily(plot_dir, family, family_entry.second);
    files.insert(files.end(), family_files.begin(), family_files.end());
  }
  return files;
}

}  // namespace

std::vector<std::string> writePlots(const std::string& plot_dir,
                                    const std::vector<CellAggregate>& cells) {
  std::filesystem::create_directories(plot_dir);
  std::map<std::string, std::vector<const CellAggregate*>> by_scenario;  // by scene
  for (const auto& c : cells) by_scenario[sceneAndVariant(c.scenario).first].push_back(&c);
  std::vector<std::string> files;
  for (const auto& [scenario, sc] : by_scenario) {
    const std::string base =
        (std::filesystem::path(plot_dir) / safePathComponent(scenario)).string();
    int runs_lo = sc.front()->n, runs_hi = sc.front()->n;
    for (const CellAggregate* c : sc) {
      runs_lo = std::min(runs_lo, c->n);
      runs_hi = std::max(runs_hi, c->n);
    }
    const std::string runs =
        runs_lo == runs_hi ? std::to_string(runs_lo) : fmt::format("{}-{}", runs_lo, runs_hi);
    viz::ChartOptions o;
    o.x_label = "one-way network delay (ms)";

    o.title = fmt::format("{}: collision-free runs (95% Wilson interval, n = {} per point)",
                          scenario, runs);
    o.y_label = "collision-free runs (%)";
    o.y_min = 0.0;
    o.y_max = 100.0;
    viz::saveLineChart(base + "_collision_free.png", o, seriesByMode(sc, [](const auto& c) {
                         const Interval i = c.collision_free_rate;
                         return Interval{100 * i.estimate, 100 * i.lo, 100 * i.hi};
                       }));
    files.push_back(base + "_collision_free.png");

    o.y_min.reset();
    o.y_max.reset();
    o.title = fmt::format("{}: stops per drone (mean, 95% t interval)", scenario);
    o.y_label = "stops per drone";
    viz::saveLineChart(base + "_stops.png", o,
                       seriesByMode(sc, [](const auto& c) { return c.stops; }));
    files.push_back(base + "_stops.png");

    o.title = fmt::format("{}: travel time (mean, 95% t interval)", scenario);
    o.y_label = "mean travel time (s)";
    viz::saveLineChart(base + "_travel_time.png", o,
                       seriesByMode(sc, [](const auto& c) { return c.travel_time_s; }));
    files.push_back(base + "_travel_time.png");

    o.title =
        fmt::format("{}: failed delay checks per run, all drones (mean, 95% t interval)", scenario);
    o.y_label = "failed delay checks per run";
    viz::saveLineChart(base + "_delay_check_failures.png", o,
                       seriesByMode(sc, [](const auto& c) { return c.delay_check_failures; }));
    files.push_back(base + "_delay_check_failures.png");

    o.title = fmt::format("{}: measured planning CPU per run, all drones (mean, 95% t interval)",
                          scenario);
    o.y_label = "planning CPU per run (s)";
    viz::saveLineChart(base + "_planning_cpu.png", o,
                       seriesByMode(sc, [](const auto& c) { return c.planning_cpu_s; }));
    files.push_back(base + "_planning_cpu.png");

    o.title = fmt::format("{}: replan success, plan calls of all runs pooled (waiting plans count)",
                          scenario);
    o.y_label = "plan calls that returned a trajectory (%)";
    o.y_min = 0.0;
    o.y_max = 100.0;
    viz::saveLineChart(
        base + "_replan_success.png", o, seriesByMode(sc, [](const auto& c) {
          return Interval{c.replan_success_pct, c.replan_success_pct, c.replan_success_pct};
        }));
    files.push_back(base + "_replan_success.png");
    o.y_min.reset();
    o.y_max.reset();

    const auto variants = variantIndex(sc);
    std::vector<const CellAggregate*> ordered = sc;
    std::stable_sort(ordered.begin(), ordered.end(), [&](const auto* a, const auto* b) {
      return std::make_tuple(variantOf(variants, *a), modeRank(a->mode), a->perception,
                             a->delay_ms) < std::make_tuple(variantOf(variants, *b),
                                                            modeRank(b->mode), b->perception,
                                                            b->delay_ms);
    });
    std::vector<viz::Box> boxes;
    for (const CellAggregate* c : ordered) {
      boxes.push_back(viz::boxOf(fmt::format("{} {}ms", cellLabel(*c), c->delay_ms), cellLabel(*c),
                                 cellColor(*c, variantOf(variants, *c)),
                                 c->compute_ms_run_medians));
    }
    o.title = fmt::format("{}: replan compute time, per-run median (min/quartiles/max)", scenario);
    o.x_label = "mode and delay";
    o.y_label = "replan compute median (ms)";
    o.width_px = std::max(800, 70 * static_cast<int>(boxes.size()) + 120);
    viz::saveBoxPlot(base + "_compute.png", o, boxes);
    files.push_back(base + "_compute.png");
  }
  const auto by_drones = plotsAgainstDroneCount(plot_dir, cells);
  files.insert(files.end(), by_drones.begin(), by_drones.end());
  return files;
}

}  // namespace swarmplan::bench
