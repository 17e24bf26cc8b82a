#include "swarmplan/config/yaml_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include "swarmplan/common/safe_path.h"

namespace swarmplan::config {
namespace {

std::string typeName(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Scalar:
      return fmt::format("scalar '{}'", n.Scalar());
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "nothing";
  }
}

std::string rangeText(double lo, double hi) {
  const double inf = std::numeric_limits<double>::infinity();
  if (lo == -inf && hi == inf) return "any number";
  if (hi == inf) return fmt::format(">= {}", lo);
  if (lo == -inf) return fmt::format("<= {}", hi);
  return fmt::format("in [{}, {}]", lo, hi);
}

}  // namespace

void requirePrintableUtf8(const std::string& value, const std::string& file, const YAML::Node& node,
                          const std::string& key) {
  if (!isValidUtf8(value)) {
    failAt(file, node, key, "is not valid UTF-8 (allowed: UTF-8 text)");
  }
  for (const char c : value) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
      failAt(file, node, key,
             fmt::format("contains the control character 0x{:02X} (allowed: printable UTF-8 text)",
                         static_cast<unsigned>(static_cast<unsigned char>(c))));
    }
  }
}

void failAt(const std::string& file, const YAML::Node& node, const std::string& path,
            const std::string& message) {
  const int line = node.IsDefined() ? node.Mark().line + 1 : 0;
  if (line > 0) throw ConfigError(fmt::format("{}:{}: {}: {}", file, line, path, message));
  throw ConfigError(fmt::format("{}: {}: {}", file, path, message));
}

YamlReader::YamlReader(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    failAt(file_, node_, path_.empty() ? "(top level)" : path_,
           fmt::format("expected a mapping of keys, got {}", typeName(node_)));
  }
}

std::string YamlReader::keyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

int YamlReader::lineOf(const std::string& key) const {
  if (!node_.IsMap()) return 0;
  const YAML::Node n = node_[key];
  return n.IsDefined() ? n.Mark().line + 1 : node_.Mark().line + 1;
}

void YamlReader::fail(const std::string& key, const std::string& message) const {
  const int line = lineOf(key);
  if (line > 0) throw ConfigError(fmt::format("{}:{}: {}: {}", file_, line, keyPath(key), message));
  throw ConfigError(fmt::format("{}: {}: {}", file_, keyPath(key), message));
}

bool YamlReader::has(const std::string& key) const {
  if (!node_.IsMap() || !node_[key].IsDefined()) return false;
  refuseNull(key);
  return true;
}

void YamlReader::refuseNull(const std::string& key) const {
  const YAML::Node n = node_[key];
  if (!n.IsNull()) return;
  // The key's own line: an empty value's mark is where the next token starts.
  for (const auto& kv : node_) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) {
      throw ConfigError(fmt::format(
          "{}:{}: {}: is null, it has no value (allowed: a value, or leave the key out for its "
          "default)",
          file_, kv.first.Mark().line + 1, keyPath(key)));
    }
  }
  fail(key, "is null, it has no value (allowed: a value, or leave the key out for its default)");
}

YAML::Node YamlReader::node(const std::string& key) {
  read_.insert(key);
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  if (node_[key].IsDefined()) refuseNull(key);
  return node_[key];
}

YamlReader YamlReader::child(const std::string& key) {
  read_.insert(key);
  if (!has(key)) return YamlReader(YAML::Node(YAML::NodeType::Null), file_, keyPath(key));
  return YamlReader(node_[key], file_, keyPath(key));
}

double YamlReader::toDouble(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(key, fmt::format("expected a number, got {}", typeName(n)));
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, fmt::format("expected a number, got '{}'", n.Scalar()));
  }
  if (!std::isfinite(v)) fail(key, fmt::format("expected a finite number, got '{}'", n.Scalar()));
  return v;
}

std::optional<double> YamlReader::getOptionalDouble(const std::string& key, double lo, double hi) {
  read_.insert(key);
  if (!has(key)) return std::nullopt;
  const double v = toDouble(node_[key], key);
  if (v < lo || v > hi)
    fail(key, fmt::format("{} is out of range (allowed: {})", v, rangeText(lo, hi)));
  return v;
}

double YamlReader::getDouble(const std::string& key, double fallback, double lo, double hi) {
  return getOptionalDouble(key, lo, hi).value_or(fallback);
}

double YamlReader::requireDouble(const std::string& key, double lo, double hi) {
  if (!has(key))
    fail(key, fmt::format("required number is missing (allowed: {})", rangeText(lo, hi)));
  return *getOptionalDouble(key, lo, hi);
}

int YamlReader::getInt(const std::string& key, int fallback, int lo, int hi) {
  read_.insert(key);
  if (!has(key)) return fallback;
  const YAML::Node n = node_[key];
  long long v = 0;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    fail(key, fmt::format("expected an integer, got {}", typeName(n)));
  }
  if (v < lo || v > hi)
    fail(key, fmt::format("{} is out of range (allowed: integer in [{}, {}])", v, lo, hi));
  return static_cast<int>(v);
}

std::uint64_t YamlReader::getSeed(const std::string& key, std::uint64_t fallback) {
  read_.insert(key);
  if (!has(key)) return fallback;
  const YAML::Node n = node_[key];
  try {
    if (!n.IsScalar() || (!n.Scalar().empty() && n.Scalar()[0] == '-')) {
      throw YAML::Exception(YAML::Mark(), "");
    }
    return n.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    fail(key, fmt::format("expected a non-negative integer seed, got {}", typeName(n)));
  }
}

std::string YamlReader::getString(const std::string& key, const std::string& fallback) {
  read_.insert(key);
  if (!has(key)) return fallback;
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) fail(key, fmt::format("expected a string, got {}", typeName(n)));
  requirePrintableUtf8(n.Scalar(), file_, n, keyPath(key));
  return n.Scalar();
}

std::string YamlReader::getChoice(const std::string& key, const std::string& fallback,
                                  const std::set<std::string>& choices) {
  const std::string v = getString(key, fallback);
  if (choices.count(v) == 0) {
    std::string allowed;
    for (const auto& c : choices) allowed += (allowed.empty() ? "" : ", ") + c;
    fail(key, fmt::format("'{}' is not allowed (allowed: {})", v, allowed));
  }
  return v;
}

std::vector<std::string> YamlReader::getNameList(const std::string& key,
                                                 const std::vector<std::string>& allowed) {
  read_.insert(key);
  std::vector<std::string> out;
  if (!has(key)) return out;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) fail(key, fmt::format("expected a list [a, b, ...], got {}", typeName(n)));
  std::string names;
  for (const auto& a : allowed) names += (names.empty() ? "" : ", ") + a;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) {
      fail(key, fmt::format("entry {} is {} (allowed: {})", i, typeName(n[i]), names));
    }
    const std::string v = n[i].Scalar();
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      fail(key, fmt::format("'{}' is not allowed (allowed: {})", v, names));
    }
    out.push_back(v);
  }
  return out;
}

Vec3 YamlReader::requireVec3(const std::string& key) {
  read_.insert(key);
  if (!has(key)) fail(key, "required [x, y, z] is missing");
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() != 3)
    fail(key, fmt::format("expected [x, y, z], got {}", typeName(n)));
  Vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = toDouble(n[i], key);
  return v;
}

Vec3 YamlReader::requireVec3(const std::string& key, double lo, double hi) {
  const Vec3 v = requireVec3(key);
  for (int i = 0; i < 3; ++i) {
    if (v[i] < lo || v[i] > hi) {
      fail(key, fmt::format("[{}, {}, {}] has an entry out of range (allowed: every entry {})",
                            v.x(), v.y(), v.z(), rangeText(lo, hi)));
    }
  }
  return v;
}

Vec2 YamlReader::requireVec2(const std::string& key) {
  read_.insert(key);
  if (!has(key)) fail(key, "required [x, y] is missing");
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() != 2)
    fail(key, fmt::format("expected [x, y], got {}", typeName(n)));
  return Vec2(toDouble(n[0], key), toDouble(n[1], key));
}

void YamlReader::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    // A complex key ("? [a]" or "? {a: 1}") cannot be converted to a name (yaml-cpp would throw
    // its bad-conversion exception, which is no ConfigError).
    if (!kv.first.IsScalar()) {
      throw ConfigError(fmt::format("{}:{}: {}: a key is {} (allowed: names)", file_,
                                    kv.first.Mark().line + 1, path_.empty() ? "(top level)" : path_,
                                    typeName(kv.first)));
    }
    const std::string key = kv.first.Scalar();
    if (read_.count(key) == 0) {
      std::string known;
      for (const auto& k : read_) known += (known.empty() ? "" : ", ") + k;
      const int line = kv.first.Mark().line + 1;
      throw ConfigError(fmt::format("{}:{}: {}: unknown key (known keys here: {})", file_, line,
                                    keyPath(key), known));
    }
  }
}

}  // namespace swarmplan::config
