#include "swarmplan/viz/replay_data.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

#include "swarmplan/analysis/states_csv.h"
#include "swarmplan/common/agent_event_kind.h"
#include "swarmplan/common/check.h"
#include "swarmplan/map/map_json.h"
#include "swarmplan/map/obstacle_field.h"
#include "swarmplan/traj/trajectory_msg.h"

namespace swarmplan::viz {
namespace {

/// Millimetres (and milliseconds) are plenty for a picture and keep the page small.
double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

nlohmann::json vec(const Vec3& v) { return {round3(v.x()), round3(v.y()), round3(v.z())}; }

std::string requireFile(const std::string& dir, const std::string& name) {
  const std::string path = dir + "/" + name;
  if (!std::filesystem::is_regular_file(path)) {
    throw UsageError(
        fmt::format("{}: missing (not a run directory of sim, launch or bench?)", path));
  }
  return path;
}

nlohmann::json readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UsageError(fmt::format("{}: cannot open", path));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(fmt::format("{}: malformed JSON: {}", path, e.what()));
  }
}

struct Trajectories {
  std::vector<nlohmann::json> per_agent;
  std::vector<double> radius;  // NaN until the drone's first message
};

Trajectories readTrajectories(const std::string& path, std::size_t agents, double step_s) {
  Trajectories out;
  out.per_agent.assign(agents, nlohmann::json::array());
  out.radius.assign(agents, std::numeric_limits<double>::quiet_NaN());
  std::ifstream in(path);
  if (!in) throw UsageError(fmt::format("{}: cannot open", path));
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    traj::TrajectoryMsg msg;
    if (const auto err = traj::fromJsonString(line, &msg)) {
      throw UsageError(fmt::format("{}:{}: {}", path, line_no, *err));
    }
    if (msg.agent_id < 0 || static_cast<std::size_t>(msg.agent_id) >= agents) {
      throw UsageError(fmt::format("{}:{}: agent {} is not in states.csv ({} drones)", path,
                                   line_no, msg.agent_id, agents));
    }
    const traj::UniformBspline spline = msg.toBspline();
    const double end = spline.endTime();
    const double from = std::min(std::max(msg.stamp_s, spline.startTime()), end);
    nlohmann::json points = nlohmann::json::array();
    const int n = static_cast<int>(std::ceil((end - from) / step_s - 1e-9)) + 1;
    for (int k = 0; k < n; ++k) {
      const Vec3 p = spline.position(std::min(end, from + k * step_s));
      points.push_back(round3(p.x()));
      points.push_back(round3(p.y()));
      points.push_back(round3(p.z()));
    }
    const auto id = static_cast<std::size_t>(msg.agent_id);
    out.per_agent[id].push_back({{"t", round3(msg.stamp_s)},
                                 {"kind", traj::toString(msg.kind)},
                                 {"seq", msg.seq},
                                 {"t0", round3(from)},
                                 {"dt", step_s},
                                 {"points", std::move(points)}});
    if (std::isnan(out.radius[id])) out.radius[id] = msg.radius_m;
  }
  for (auto& list : out.per_agent) {
    std::stable_sort(list.begin(), list.end(),
                     [](const nlohmann::json& a, const nlohmann::json& b) {
                       return a["t"].get<double>() < b["t"].get<double>();
                     });
  }
  return out;
}

nlohmann::json event(double t, const std::string& kind, std::vector<int> agents,
                     const std::string& text) {
  return {{"t", round3(t)}, {"kind", kind}, {"agents", agents}, {"text", text}};
}

/// Collisions (drone-drone and drone-obstacle, the start of each contact) and the closest approach,
/// from every states.csv instant.
void addStateEvents(const std::vector<analysis::StateSample>& states,
                    const std::vector<double>& radius, const map::WorldMap& world,
                    nlohmann::json& events) {
  const std::size_t n = radius.size();
  // Bucketed exact distances (capped beyond every radius: only contacts are reported).
  const double cap_m = 0.5 + (n > 0 ? *std::max_element(radius.begin(), radius.end()) : 0.0);
  const map::ObstacleField field(world.obstacles, world.bounds, cap_m);
  std::vector<char> pair_contact(n * n, 0), obstacle_contact(n, 0);
  double closest = std::numeric_limits<double>::infinity(), closest_t = 0.0;
  int ci = -1, cj = -1;
  for (const auto& s : states) {
    for (std::size_t i = 0; i < n; ++i) {
      const double clearance = field.distance(s.positions[i]);
      const bool hit = clearance < radius[i];
      if (hit && !obstacle_contact[i]) {
        events.push_back(event(s.t_s, "obstacle_collision", {static_cast<int>(i)},
                               fmt::format("drone {} hits an obstacle (centre {:.3f} m from "
                                           "the surface, radius {:.2f} m)",
                                           i, clearance, radius[i])));
      }
      obstacle_contact[i] = hit;
      for (std::size_t j = i + 1; j < n; ++j) {
        const double d = (s.positions[i] - s.positions[j]).norm();
        if (d < closest) {
          closest = d;
          closest_t = s.t_s;
          ci = static_cast<int>(i);
          cj = static_cast<int>(j);
        }
        const bool contact = d < radius[i] + radius[j];
        char& was = pair_contact[i * n + j];
        if (contact && !was) {
          events.push_back(event(s.t_s, "collision", {static_cast<int>(i), static_cast<int>(j)},
                                 fmt::format("drones {} and {} collide ({:.3f} m apart, radii "
                                             "sum {:.2f} m)",
                                             i, j, d, radius[i] + radius[j])));
        }
        was = contact;
      }
    }
  }
  if (ci >= 0) {
    events.push_back(event(
        closest_t, "closest_approach", {ci, cj},
        fmt::format("closest approach: drones {} and {}, {:.3f} m apart "
                    "(radii sum {:.2f} m)",
                    ci, cj, closest,
                    radius[static_cast<std::size_t>(ci)] + radius[static_cast<std::size_t>(cj)])));
  }
}

/// The timeline text of an agent event by its name (common/agent_event_kind.h); a kind this
/// build does not know (a newer run's) is shown by its name.
std::string eventText(const std::string& kind) {
  const std::optional<AgentEventKind> k = parseEnum<AgentEventKind>(kind);
  if (!k) return kind;
  switch (*k) {
    case AgentEventKind::kDelayCheckFailure:
      return "delay check failed, new trajectory dropped";
    case AgentEventKind::kEmergencyStop:
      return "emergency stop (brake)";
    case AgentEventKind::kGiveWay:
      return "gave way to a waiting peer";
    case AgentEventKind::kPeerFlagged:
      return "flagged a peer: its word is at odds with what it does";
  }
  return kind;
}

}  // namespace

nlohmann::json loadReplayData(const std::string& run_dir, const ReplayOptions& options) {
  if (!std::filesystem::is_directory(run_dir)) {
    throw UsageError(fmt::format("{}: no such run directory", run_dir));
  }
  const std::string summary_path = requireFile(run_dir, "summary.json");
  const std::string states_path = requireFile(run_dir, "states.csv");
  const std::string trajs_path = requireFile(run_dir, "trajectories.jsonl");
  const std::string map_path = requireFile(run_dir, "map.json");

  const nlohmann::json summary = readJsonFile(summary_path);
  if (!summary.is_object() || !summary.contains("agents") || !summary["agents"].is_array()) {
    throw UsageError(fmt::format("{}: no \"agents\" array", summary_path));
  }
  map::WorldMap world;
  try {
    world = map::worldFromJson(readJsonFile(map_path));
  } catch (const UsageError&) {
    throw;
  } catch (const std::exception& e) {
    std::string what = e.what();  // "map.json: field ...": name the whole path once
    if (what.rfind("map.json: ", 0) == 0) what = what.substr(10);
    throw UsageError(fmt::format("{}: {}", map_path, what));
  }
  std::vector<analysis::StateSample> states;
  try {
    states = analysis::readStatesCsv(states_path);
  } catch (const std::exception& e) {
    const std::string what = e.what();  // readStatesCsv names the file (and line) itself
    throw UsageError(what.find(states_path) != std::string::npos
                         ? what
                         : fmt::format("{}: {}", states_path, what));
  }
  if (states.empty()) throw UsageError(fmt::format("{}: no states", states_path));
  const std::size_t n = states.front().positions.size();
  if (n == 0) throw UsageError(fmt::format("{}: no drones", states_path));

  Trajectories trajs = readTrajectories(trajs_path, n, options.trajectory_step_s);
  std::vector<double> radius(n, options.default_radius_m);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isnan(trajs.radius[i])) radius[i] = trajs.radius[i];
  }

  // A field of the wrong type names the file too.
  auto field = [&](const char* key, auto fallback) {
    try {
      return summary.value(key, fallback);
    } catch (const nlohmann::json::exception& e) {
      throw UsageError(fmt::format("{}: {}: {}", summary_path, key, e.what()));
    }
  };
  nlohmann::json data;
  data["format"] = "swarmplan-replay-1";
  data["run"] = {{"dir", std::filesystem::absolute(run_dir).lexically_normal().string()},
                 {"scenario", field("scenario", std::string())},
                 {"mode", field("mode", std::string())},
                 {"delay_ms", field("delay_ms", 0.0)},
                 {"num_agents", n},
                 {"t_start", round3(states.front().t_s)},
                 {"t_end", round3(states.back().t_s)},
                 {"state_step_s", options.state_step_s},
                 // A run that `launch --recover` completed after its launcher died.
                 {"partial", field("partial", false)},
                 {"partial_reason", field("partial_reason", std::string())}};
  data["bounds"] = {{"min", vec(world.bounds.min)}, {"max", vec(world.bounds.max)}};
  data["obstacles"] = map::toJson(world)["obstacles"];

  nlohmann::json events = nlohmann::json::array();
  nlohmann::json agents = nlohmann::json::array();
  for (std::size_t i = 0; i < n; ++i) {
    nlohmann::json s =
        i < summary["agents"].size() ? summary["agents"][i] : nlohmann::json::object();
    if (!s.is_object())
      throw UsageError(fmt::format("{}: agents[{}] is not an object", summary_path, i));
    if (s.contains("events") && s["events"].is_array()) {
      for (const auto& e : s["events"]) {
        if (!e.is_object() || !e.contains("t") || !e["t"].is_number() || !e.contains("kind") ||
            !e["kind"].is_string()) {
          throw UsageError(
              fmt::format("{}: agents[{}].events: an entry without t or kind", summary_path, i));
        }
        const std::string kind = e["kind"].get<std::string>();
        events.push_back(event(e["t"].get<double>(), kind, {static_cast<int>(i)},
                               fmt::format("drone {}: {}", i, eventText(kind))));
      }
      s.erase("events");
    }
    agents.push_back({{"id", i}, {"radius", radius[i]}, {"summary", s}});
  }
  data["agents"] = agents;

  nlohmann::json times = nlohmann::json::array();
  nlohmann::json rows = nlohmann::json::array();
  double last_t = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < states.size(); ++k) {
    const auto& s = states[k];
    const bool last = k + 1 == states.size();
    if (!last && s.t_s < last_t + options.state_step_s - 1e-9) continue;
    last_t = s.t_s;
    nlohmann::json row = nlohmann::json::array();
    for (std::size_t i = 0; i < n; ++i) {
      for (int a = 0; a < 3; ++a) row.push_back(round3(s.positions[i][a]));
      for (int a = 0; a < 3; ++a) row.push_back(round3(s.velocities[i][a]));
    }
    times.push_back(round3(s.t_s));
    rows.push_back(std::move(row));
  }
  data["times"] = std::move(times);
  data["states"] = std::move(rows);
  data["trajectories"] = std::move(trajs.per_agent);

  addStateEvents(states, radius, world, events);
  std::stable_sort(events.begin(), events.end(),
                   [](const nlohmann::json& a, const nlohmann::json& b) {
                     return a["t"].get<double>() < b["t"].get<double>();
                   });
  data["events"] = std::move(events);
  return data;
}

}  // namespace swarmplan::viz
