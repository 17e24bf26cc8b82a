#include "swarmplan/bench/plots.h"

#include <fmt/format.h>

#include <array>
#include <filesystem>
#include <functional>
#include <map>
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

/// The mode's colour, darker for the runs with perception on.
viz::Rgb cellColor(const CellAggregate& c) {
  viz::Rgb col = modeColor(c.mode);
  if (c.perception == "on") col = {0.55 * col.r, 0.55 * col.g, 0.55 * col.b};
  return col;
}

/// "cdd", or "cdd perception" for the runs with perception on.
std::string cellLabel(const CellAggregate& c) {
  return c.perception == "on" ? c.mode + " perception" : c.mode;
}

using Metric = std::function<Interval(const CellAggregate&)>;

/// One series per (mode, perception) of the scenario's cells: metric against delay.
std::vector<viz::Series> seriesByMode(const std::vector<const CellAggregate*>& cells,
                                      const Metric& metric) {
  std::map<std::tuple<int, std::string, std::string>, viz::Series> by_mode;
  for (const CellAggregate* c : cells) {
    auto& s = by_mode[{modeRank(c->mode), c->mode, c->perception}];
    s.label = cellLabel(*c);
    s.color = cellColor(*c);
    const Interval i = metric(*c);
    s.x.push_back(c->delay_ms);
    s.y.push_back(i.estimate);
    s.lo.push_back(i.lo);
    s.hi.push_back(i.hi);
  }
  std::vector<viz::Series> out;
  for (auto& [key, s] : by_mode) out.push_back(std::move(s));
  return out;
}

}  // namespace

std::vector<std::string> writePlots(const std::string& plot_dir,
                                    const std::vector<CellAggregate>& cells) {
  std::filesystem::create_directories(plot_dir);
  std::map<std::string, std::vector<const CellAggregate*>> by_scenario;
  for (const auto& c : cells) by_scenario[c.scenario].push_back(&c);
  std::vector<std::string> files;
  for (const auto& [scenario, sc] : by_scenario) {
    const std::string base =
        (std::filesystem::path(plot_dir) / safePathComponent(scenario)).string();
    const int runs = sc.front()->n;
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

    std::vector<const CellAggregate*> ordered = sc;
    std::stable_sort(ordered.begin(), ordered.end(), [](const auto* a, const auto* b) {
      return std::make_tuple(modeRank(a->mode), a->perception, a->delay_ms) <
             std::make_tuple(modeRank(b->mode), b->perception, b->delay_ms);
    });
    std::vector<viz::Box> boxes;
    for (const CellAggregate* c : ordered) {
      boxes.push_back(viz::boxOf(fmt::format("{} {}ms", cellLabel(*c), c->delay_ms), cellLabel(*c),
                                 cellColor(*c), c->compute_ms_run_medians));
    }
    o.title = fmt::format("{}: replan compute time, per-run median (min/quartiles/max)", scenario);
    o.x_label = "mode and delay";
    o.y_label = "replan compute median (ms)";
    o.width_px = std::max(800, 70 * static_cast<int>(boxes.size()) + 120);
    viz::saveBoxPlot(base + "_compute.png", o, boxes);
    files.push_back(base + "_compute.png");
  }
  return files;
}

}  // namespace swarmplan::bench
