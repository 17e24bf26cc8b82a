#include "swarmplan/bench/suite.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <new>
#include <set>

#include "swarmplan/common/safe_path.h"
#include "swarmplan/config/input_limits.h"
#include "swarmplan/config/yaml_reader.h"

namespace swarmplan::bench {
namespace {

namespace fs = std::filesystem;
using config::failAt;
using config::YamlReader;

/// The list under `key`; fails when it is absent, not a list or empty.
YAML::Node requireList(YamlReader& r, const std::string& key, const std::string& what) {
  const YAML::Node n = r.node(key);
  if (!n.IsDefined() || n.IsNull())
    r.fail(key, fmt::format("required list of {} is missing", what));
  if (!n.IsSequence()) r.fail(key, fmt::format("expected a list of {}", what));
  if (n.size() == 0) r.fail(key, fmt::format("must list at least one of {}", what));
  return n;
}

std::string scalarAt(const YAML::Node& n, const std::string& file, const std::string& path) {
  if (!n.IsScalar()) failAt(file, n, path, "expected a string");
  config::requirePrintableUtf8(n.Scalar(), file, n, path);
  return n.Scalar();
}

double numberAt(const YAML::Node& n, const std::string& file, const std::string& path, double lo,
                double hi) {
  double v = 0.0;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    failAt(file, n, path, "expected a number");
  }
  if (!(v >= lo && v <= hi)) {
    failAt(file, n, path, fmt::format("{} is out of range (allowed: [{}, {}])", v, lo, hi));
  }
  return v;
}

std::string resolveScenario(const std::string& rel, const std::string& suite_file,
                            const YAML::Node& n, const std::string& path) {
  // fs::exists without the exception: a path the system cannot look up (a component longer than
  // NAME_MAX, no permission on a directory) is an error of this entry, not a filesystem_error.
  const auto exists = [&](const fs::path& q) {
    std::error_code ec;
    const bool found = fs::exists(q, ec);
    if (ec) {
      failAt(suite_file, n, path,
             fmt::format("'{}' cannot be looked up: {} (allowed: a readable scenario file)", rel,
                         ec.message()));
    }
    return found;
  };
  const fs::path p(rel);
  if (p.is_absolute()) {
    if (!exists(p)) failAt(suite_file, n, path, fmt::format("'{}' does not exist", rel));
    return rel;
  }
  const fs::path beside = fs::path(suite_file).parent_path() / p;
  if (exists(beside)) return beside.lexically_normal().string();
  if (exists(p)) return p.lexically_normal().string();
  failAt(suite_file, n, path,
         fmt::format("'{}' found neither beside the suite file ({}) nor from the current "
                     "directory (run from the repository root)",
                     rel, beside.string()));
}

/// The same scenario file twice with the same perception setting is refused (its runs would
/// collide); with `{file, perception}` entries of different settings it is one scenario, two ways.
/// A list of delay modes under `key` (each once); `prefix` leads the key's path in messages.
std::vector<swarm::DelayMode> readModes(YamlReader& r, const std::string& key,
                                        const std::string& source, const std::string& prefix) {
  const YAML::Node modes =
      requireList(r, key, "delay modes (" + enumNamesJoined<swarm::DelayMode>() + ")");
  std::vector<swarm::DelayMode> out;
  std::set<std::string> seen_modes;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const std::string path = fmt::format("{}{}[{}]", prefix, key, i);
    const std::string m = scalarAt(modes[i], source, path);
    const std::optional<swarm::DelayMode> mode = parseEnum<swarm::DelayMode>(m);
    if (!mode) {
      failAt(
          source, modes[i], path,
          fmt::format("'{}' is not allowed (allowed: {})", m, enumNamesJoined<swarm::DelayMode>()));
    }
    if (!seen_modes.insert(m).second) failAt(source, modes[i], path, fmt::format("'{}' twice", m));
    out.push_back(*mode);
  }
  return out;
}

void refuseRepeatedScenarios(const Suite& s, const YAML::Node& scen) {
  for (std::size_t j = 1; j < s.scenario_files.size(); ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      std::error_code ec;
      const bool same = s.scenario_files[i] == s.scenario_files[j] ||
                        fs::equivalent(s.scenario_files[i], s.scenario_files[j], ec);
      if (same && s.scenario_perception[i] == s.scenario_perception[j]) {
        failAt(s.source_file, scen[j], fmt::format("scenarios[{}]", j),
               fmt::format("'{}' is already scenarios[{}] (allowed: each scenario once)",
                           s.scenario_files[j], i));
      }
    }
  }
}

}  // namespace

std::string toString(StatesPolicy policy) { return std::string(enumName(policy)); }

Suite parseSuite(const std::string& yaml_text, const std::string& source) {
  if (!isValidUtf8(source)) {
    throw config::ConfigError(
        fmt::format("{}: the file name is not valid UTF-8 (allowed: UTF-8 paths)", source));
  }
  const YAML::Node root = config::loadYamlDocument(yaml_text, source);
  if (!root.IsDefined() || root.IsNull()) {
    throw config::ConfigError(fmt::format("{}: empty suite file", source));
  }
  YamlReader r(root, source, "");
  Suite s;
  s.source_file = source;
  s.name = r.getString("name", fs::path(source).stem().string());

  const YAML::Node scen = requireList(r, "scenarios", "scenario files");
  for (std::size_t i = 0; i < scen.size(); ++i) {
    const std::string path = fmt::format("scenarios[{}]", i);
    if (scen[i].IsMap()) {  // {file: X, perception: on|off}
      YamlReader e(scen[i], source, path);
      const YAML::Node file = e.node("file");
      if (!file.IsDefined() || file.IsNull()) e.fail("file", "required scenario file is missing");
      s.scenario_files.push_back(
          resolveScenario(scalarAt(file, source, path + ".file"), source, file, path + ".file"));
      std::optional<bool> per;
      if (e.has("perception")) per = e.getChoice("perception", "off", {"on", "off"}) == "on";
      s.scenario_perception.push_back(per);
      std::vector<swarm::DelayMode> entry_modes;
      if (e.has("modes")) entry_modes = readModes(e, "modes", source, path + ".");
      s.scenario_modes.push_back(std::move(entry_modes));
      s.scenario_trials.push_back(e.has("trials") ? std::optional<int>(e.getInt("trials", 1, 1, 100000))
                                                  : std::nullopt);
      e.finish();
      continue;
    }
    s.scenario_files.push_back(
        resolveScenario(scalarAt(scen[i], source, path), source, scen[i], path));
    s.scenario_perception.emplace_back();
    s.scenario_modes.emplace_back();
    s.scenario_trials.emplace_back();
  }
  refuseRepeatedScenarios(s, scen);
  s.modes = readModes(r, "modes", source, "");
  const YAML::Node delays = requireList(r, "delays_ms", "one-way delays in ms");
  for (std::size_t i = 0; i < delays.size(); ++i) {
    const std::string path = fmt::format("delays_ms[{}]", i);
    const double d = numberAt(delays[i], source, path, 0, 10000);
    if (std::find(s.delays_ms.begin(), s.delays_ms.end(), d) != s.delays_ms.end()) {
      failAt(source, delays[i], path, fmt::format("{} ms twice (allowed: each delay once)", d));
    }
    s.delays_ms.push_back(d);
  }
  const YAML::Node dc = r.node("delta_dc_ms");
  if (dc.IsDefined() && !dc.IsNull()) {
    if (!dc.IsSequence()) r.fail("delta_dc_ms", "expected a list parallel to delays_ms");
    if (dc.size() != delays.size()) {
      r.fail("delta_dc_ms", fmt::format("has {} entries but delays_ms has {} (must be parallel)",
                                        dc.size(), delays.size()));
    }
    for (std::size_t i = 0; i < dc.size(); ++i) {
      s.delta_dc_ms.push_back(
          numberAt(dc[i], source, fmt::format("delta_dc_ms[{}]", i), 0, 100000));
    }
  }
  const YAML::Node per = r.node("perception");
  if (per.IsDefined() && !per.IsNull()) {
    if (!per.IsSequence() || per.size() == 0) {
      r.fail("perception", "expected a non-empty list of on | off");
    }
    std::set<std::string> seen;
    for (std::size_t i = 0; i < per.size(); ++i) {
      const std::string path = fmt::format("perception[{}]", i);
      const std::string v = scalarAt(per[i], source, path);
      if (v != "on" && v != "off") {
        failAt(source, per[i], path, fmt::format("'{}' is not allowed (allowed: on, off)", v));
      }
      if (!seen.insert(v).second) failAt(source, per[i], path, fmt::format("'{}' twice", v));
      s.perception.push_back(v == "on");
    }
    for (std::size_t i = 0; i < s.scenario_perception.size(); ++i) {
      if (s.scenario_perception[i]) {
        failAt(source, scen[i], fmt::format("scenarios[{}].perception", i),
               "cannot be combined with the suite's perception axis (drop one of them)");
      }
    }
  }
  s.trials = r.getInt("trials", s.trials, 1, 100000);
  if (r.has("vary_map_seed")) {
    const YAML::Node v = r.node("vary_map_seed");
    try {
      s.vary_map_seed = v.as<bool>();
    } catch (const YAML::Exception&) {
      r.fail("vary_map_seed", fmt::format("expected true or false, got '{}'", v.Scalar()));
    }
  } else {
    (void)r.node("vary_map_seed");
  }
  s.compute = r.getEnum("compute", s.compute);
  s.time_limit_s = r.getOptionalDouble("time_limit_s", 0.1, 36000.0);
  s.write_states = r.getEnum("write_states", s.write_states);
  r.finish();
  return s;
}

Suite loadSuite(const std::string& path) {
  try {
    return parseSuite(config::readInputFile(path, "suite"), path);
  } catch (const std::bad_alloc&) {
    config::failOutOfMemory(path, "suite");
  }
}

}  // namespace swarmplan::bench
