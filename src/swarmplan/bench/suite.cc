#include "swarmplan/bench/suite.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <new>
#include <set>

#include "swarmplan/common/safe_path.h"
#include "swarmplan/config/input_limits.h"
#include "swarmplan/config/parameters.h"
#include "swarmplan/config/scenario_loader.h"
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

/// A list of one-way delays in ms (each once); `prefix` leads the key's path in messages.
std::vector<double> readDelays(const YAML::Node& delays, const std::string& source,
                               const std::string& prefix) {
  std::vector<double> out;
  for (std::size_t i = 0; i < delays.size(); ++i) {
    const std::string path = fmt::format("{}delays_ms[{}]", prefix, i);
    const double d = numberAt(delays[i], source, path, 0, 10000);
    if (std::find(out.begin(), out.end(), d) != out.end()) {
      failAt(source, delays[i], path, fmt::format("{} ms twice (allowed: each delay once)", d));
    }
    out.push_back(d);
  }
  return out;
}

/// `{file, name, perception, modes, delays_ms, trials, seed, map_seed, set}`.
SuiteEntry readEntry(const YAML::Node& n, const std::string& source, const std::string& path) {
  YamlReader e(n, source, path);
  SuiteEntry entry;
  const YAML::Node file = e.node("file");
  if (!file.IsDefined() || file.IsNull()) e.fail("file", "required scenario file is missing");
  entry.file = resolveScenario(scalarAt(file, source, path + ".file"), source, file, path + ".file");
  if (e.has("name")) {
    entry.name = scalarAt(e.node("name"), source, path + ".name");
    if (entry.name->empty()) e.fail("name", "must not be empty");
  }
  if (e.has("perception")) entry.perception = e.getChoice("perception", "off", {"on", "off"}) == "on";
  if (e.has("modes")) entry.modes = readModes(e, "modes", source, path + ".");
  if (e.has("delays_ms")) {
    entry.delays_ms = readDelays(requireList(e, "delays_ms", "one-way delays in ms"), source,
                                 path + ".");
  }
  if (e.has("trials")) entry.trials = e.getInt("trials", 1, 1, 100000);
  if (e.has("seed")) entry.seed = e.getSeed("seed", 0);
  if (e.has("map_seed")) entry.map_seed = e.getSeed("map_seed", 0);
  if (e.has("set")) {
    const YAML::Node set = requireList(e, "set", "section.key=value settings");
    for (std::size_t j = 0; j < set.size(); ++j) {
      entry.set.push_back(scalarAt(set[j], source, fmt::format("{}.set[{}]", path, j)));
    }
  }
  e.finish();
  return entry;
}

/// The same scenario file twice with the same perception setting and name is refused (its runs would
/// collide); with `{file, perception}` entries of different settings it is one scenario, two ways.
void refuseRepeatedScenarios(const Suite& s, const YAML::Node& scen) {
  for (std::size_t j = 1; j < s.entries.size(); ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      const SuiteEntry& a = s.entries[i];
      const SuiteEntry& b = s.entries[j];
      std::error_code ec;
      const bool same = a.file == b.file || fs::equivalent(a.file, b.file, ec);
      if (same && a.perception == b.perception && a.name == b.name) {
        failAt(s.source_file, scen[j], fmt::format("scenarios[{}]", j),
               fmt::format("'{}' is already scenarios[{}] (allowed: each scenario once, or "
                           "again under its own name:)",
                           b.file, i));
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
    if (scen[i].IsMap()) {
      s.entries.push_back(readEntry(scen[i], source, path));
      continue;
    }
    SuiteEntry entry;
    entry.file = resolveScenario(scalarAt(scen[i], source, path), source, scen[i], path);
    s.entries.push_back(std::move(entry));
  }
  refuseRepeatedScenarios(s, scen);
  s.modes = readModes(r, "modes", source, "");
  const YAML::Node delays = requireList(r, "delays_ms", "one-way delays in ms");
  s.delays_ms = readDelays(delays, source, "");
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
  for (std::size_t i = 0; i < s.entries.size() && !s.delta_dc_ms.empty(); ++i) {
    if (!s.entries[i].delays_ms.empty()) {
      failAt(source, scen[i], fmt::format("scenarios[{}].delays_ms", i),
             "cannot be combined with the suite's delta_dc_ms (parallel to the suite's delays)");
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
    for (std::size_t i = 0; i < s.entries.size(); ++i) {
      if (s.entries[i].perception) {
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

config::Scenario loadEntryScenario(const Suite& suite, std::size_t i) {
  const SuiteEntry& entry = suite.entries.at(i);
  config::Scenario sc = config::loadScenario(entry.file);
  for (std::size_t j = 0; j < entry.set.size(); ++j) {
    try {
      config::applySetting(sc, entry.set[j]);
    } catch (const config::ConfigError& e) {
      throw config::ConfigError(
          fmt::format("{}: scenarios[{}].set[{}]: {}", suite.source_file, i, j, e.what()));
    }
  }
  if (entry.name) sc.name = *entry.name;
  return sc;
}

std::vector<config::Scenario> loadScenarios(const Suite& suite) {
  std::vector<config::Scenario> out;
  for (std::size_t i = 0; i < suite.entries.size(); ++i) out.push_back(loadEntryScenario(suite, i));
  return out;
}

Suite loadSuite(const std::string& path) {
  try {
    return parseSuite(config::readInputFile(path, "suite"), path);
  } catch (const std::bad_alloc&) {
    config::failOutOfMemory(path, "suite");
  }
}

}  // namespace swarmplan::bench
