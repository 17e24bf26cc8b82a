#include "swarmplan/config/scenario_loader.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <new>

#include "swarmplan/common/safe_path.h"
#include "swarmplan/config/input_limits.h"
#include "swarmplan/config/section_readers.h"
#include "swarmplan/config/yaml_reader.h"
#include "swarmplan/map/forest_generator.h"

namespace swarmplan::config {
namespace {

double voxelCount(const map::Bounds& bounds, double resolution_m) {
  double count = 1.0;
  for (int a = 0; a < 3; ++a) count *= std::ceil((bounds.max[a] - bounds.min[a]) / resolution_m);
  return count;
}

/// Refuses maps whose grids would not fit in kMapMemoryCapBytes, before anything is allocated.
void checkMapMemory(const Scenario& s, const YAML::Node& root) {
  const double bytes = mapMemoryBytes(s.map, s.perception.enabled, s.agents.size());
  if (bytes <= kMapMemoryCapBytes) return;
  const Vec3 e = s.map.bounds.size();
  const double gib = 1024.0 * 1024.0 * 1024.0;
  YamlReader(root["map"], s.source_file, "map")
      .fail(
          "resolution_m",
          fmt::format("{} m over the bounds {} x {} x {} m is {:.0f} voxels: the maps would take "
                      "about {:.1f} GiB ({} bytes per voxel{}) (allowed: at most {:.0f} GiB; use "
                      "a coarser map.resolution_m or smaller map.bounds)",
                      s.map.resolution_m, e.x(), e.y(), e.z(),
                      voxelCount(s.map.bounds, s.map.resolution_m), bytes / gib, kMapBytesPerVoxel,
                      s.perception.enabled
                          ? fmt::format(" + {} per drone with perception", kFusedBytesPerVoxel)
                          : "",
                      kMapMemoryCapBytes / gib));
}

}  // namespace
double mapMemoryBytes(const MapSpec& map, bool perception, std::size_t agents) {
  const double per_voxel =
      kMapBytesPerVoxel + (perception ? kFusedBytesPerVoxel * static_cast<double>(agents) : 0.0);
  return voxelCount(map.bounds, map.resolution_m) * per_voxel;
}

void requirePerceptionMapMemory(const Scenario& s) {
  const double bytes = mapMemoryBytes(s.map, true, s.agents.size());
  if (bytes <= kMapMemoryCapBytes) return;
  const double gib = 1024.0 * 1024.0 * 1024.0;
  throw ConfigError(fmt::format(
      "{}: map.resolution_m: with perception on, the maps of {} drones would take about "
      "{:.1f} GiB (allowed: at most {:.0f} GiB; use a coarser map.resolution_m or fly it with "
      "perception off)",
      s.source_file, s.agents.size(), bytes / gib, kMapMemoryCapBytes / gib));
}

map::WorldMap buildWorld(const Scenario& s) {
  map::WorldMap world;
  world.bounds = s.map.bounds;
  world.resolution_m = s.map.resolution_m;
  if (s.map.generator) {
    std::vector<Vec3> clear;
    for (const auto& a : s.agents) {
      clear.push_back(a.start);
      clear.push_back(a.goal);
    }
    try {
      world.obstacles =
          map::generateForest(s.map.bounds, s.map.generator->forest, clear, s.map.generator->seed);
    } catch (const std::exception& e) {
      throw ConfigError(fmt::format("{}: map.generator: {}", s.source_file, e.what()));
    }
  }
  world.obstacles.insert(world.obstacles.end(), s.map.obstacles.begin(), s.map.obstacles.end());
  return world;
}

std::string toString(JitterKind kind) { return std::string(enumName(kind)); }
std::string toString(ComputeModel model) { return std::string(enumName(model)); }
std::string toString(perception::UnknownPolicy policy) { return std::string(enumName(policy)); }

void validateScenario(const Scenario& s) {
  const std::string& f = s.source_file;
  if (s.agents.empty())
    throw ConfigError(fmt::format("{}: agents: at least one agent is required", f));
  const double r = s.vehicle.radius_m;
  for (const auto& a : s.agents) {
    for (const auto& [what, p] : {std::pair{"start", a.start}, std::pair{"goal", a.goal}}) {
      const std::string key = fmt::format("agents[{}].{}", a.id, what);
      if (!s.world.bounds.contains(p)) {
        throw ConfigError(
            fmt::format("{}: {}: [{}, {}, {}] is outside the map bounds [{}, {}, {}]..[{}, {}, {}]",
                        f, key, p.x(), p.y(), p.z(), s.world.bounds.min.x(), s.world.bounds.min.y(),
                        s.world.bounds.min.z(), s.world.bounds.max.x(), s.world.bounds.max.y(),
                        s.world.bounds.max.z()));
      }
      const double d = map::signedDistance(s.world.obstacles, p);
      if (d < r) {
        throw ConfigError(fmt::format(
            "{}: {}: [{}, {}, {}] is inside an obstacle or closer to one than the drone radius "
            "(clearance {:.3f} m, allowed: >= vehicle.radius_m = {} m)",
            f, key, p.x(), p.y(), p.z(), d, r));
      }
    }
  }
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    for (std::size_t j = i + 1; j < s.agents.size(); ++j) {
      const double d = (s.agents[i].start - s.agents[j].start).norm();
      if (d < 2.0 * r) {
        throw ConfigError(fmt::format(
            "{}: agents[{}].start and agents[{}].start are {:.3f} m apart (allowed: >= 2 x "
            "vehicle.radius_m = {} m)",
            f, i, j, d, 2.0 * r));
      }
      const double g = (s.agents[i].goal - s.agents[j].goal).norm();
      if (g < 2.0 * r) {
        throw ConfigError(fmt::format(
            "{}: agents[{}].goal and agents[{}].goal are {:.3f} m apart (allowed: >= 2 x "
            "vehicle.radius_m = {} m)",
            f, i, j, g, 2.0 * r));
      }
    }
  }
}

Scenario parseScenarioSettings(const std::string& yaml_text, const std::string& source) {
  if (!isValidUtf8(source)) {
    throw ConfigError(
        fmt::format("{}: the file name is not valid UTF-8 (allowed: UTF-8 paths)", source));
  }
  const YAML::Node root = loadYamlDocument(yaml_text, source);
  YamlReader r(root, source, "");
  Scenario s;
  s.source_file = source;
  s.name = r.getString("name", std::filesystem::path(source).stem().string());
  if (s.name.empty() || s.name.size() > kMaxNameBytes) {
    r.fail("name", fmt::format("'{}' has {} bytes (allowed: 1 to {} bytes of UTF-8 text)", s.name,
                               s.name.size(), kMaxNameBytes));
  }
  s.map = sections::readMap(r.child("map"));
  s.vehicle = sections::readVehicle(r.child("vehicle"));
  s.agents = sections::readAgents(r.node("agents"), source);
  s.network = sections::readNetwork(r.child("network"));
  sections::readPlanner(r.child("planner"), s);
  sections::readSection(r.child("optimizer"), optim::optimizerParams(), s.planner.optimizer);
  sections::readSection(r.child("agent"), swarm::agentParams(), s.agent);
  sections::readSection(r.child("delay_check"), delayCheckSpecParams(), s.delay_check);
  s.simulation = sections::readSimulation(r.child("simulation"));
  s.perception = sections::readPerception(r);
  if (root.IsMap()) {
    const YAML::Node opt = root["optimizer"];
    s.preconditioner_given =
        opt.IsDefined() && opt.IsMap() && opt["smoothness_preconditioner_mu"].IsDefined();
  }
  if (!s.network.clock_offsets_ms.empty() && s.network.clock_offsets_ms.size() != s.agents.size()) {
    r.fail("network", fmt::format("clock_offset_ms lists {} offsets for {} drones (allowed: one "
                                  "per drone, or one number X for offsets drawn in [-X, X])",
                                  s.network.clock_offsets_ms.size(), s.agents.size()));
  }
  if (const std::string e = sections::cameraRateError(s); !e.empty()) {
    throw ConfigError(fmt::format("{}: {}", source, e));
  }
  r.finish();
  checkMapMemory(s, root);
  return s;
}

Scenario parseScenario(const std::string& yaml_text, const std::string& source) {
  Scenario s = parseScenarioSettings(yaml_text, source);
  s.world = buildWorld(s);
  validateScenario(s);
  return s;
}

Scenario loadScenario(const std::string& path) {
  try {
    return parseScenario(readInputFile(path, "scenario"), path);
  } catch (const std::bad_alloc&) {
    failOutOfMemory(path, "scenario");
  }
}

}  // namespace swarmplan::config
