// Checked reading of one YAML mapping: every value read is typed and range-checked, every key is
// accounted for (finish() rejects the keys nobody read), and every error names file, line and key.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "swarmplan/common/enum_names.h"
#include "swarmplan/common/types.h"
#include "swarmplan/config/config_error.h"

namespace swarmplan::config {

class YamlReader {
 public:
  /// `node` must be a mapping (or null, meaning empty); `path` is its key path ("" at the root).
  YamlReader(const YAML::Node& node, std::string file, std::string path);

  /// The key is present. A key present with no value (`key:`, `key: null`, `key: ~`) is an error
  /// naming it: a null never silently means "the default".
  [[nodiscard]] bool has(const std::string& key) const;
  /// Child mapping reader (throws if present and not a mapping). Absent -> empty reader.
  [[nodiscard]] YamlReader child(const std::string& key);
  /// The raw node of a key (marks it read); an undefined node when absent; a null one fails.
  [[nodiscard]] YAML::Node node(const std::string& key);

  double getDouble(const std::string& key, double fallback, double lo, double hi);
  std::optional<double> getOptionalDouble(const std::string& key, double lo, double hi);
  double requireDouble(const std::string& key, double lo, double hi);
  int getInt(const std::string& key, int fallback, int lo, int hi);
  std::uint64_t getSeed(const std::string& key, std::uint64_t fallback);
  std::string getString(const std::string& key, const std::string& fallback);
  /// A string from a fixed set of choices.
  std::string getChoice(const std::string& key, const std::string& fallback,
                        const std::set<std::string>& choices);
  /// An enum value by its name in EnumNames<E> (errors list every allowed name).
  template <typename E>
  E getEnum(const std::string& key, E fallback) {
    const std::vector<std::string> names = enumNames<E>();
    const std::string text =
        getChoice(key, std::string(enumName(fallback)), {names.begin(), names.end()});
    return *parseEnum<E>(text);
  }
  /// A list of enum values by name ([a, b, ...], possibly empty); absent: `fallback`.
  template <typename E>
  std::vector<E> getEnumList(const std::string& key, const std::vector<E>& fallback) {
    if (!has(key)) {
      read_.insert(key);
      return fallback;
    }
    std::vector<E> out;
    for (const std::string& text : getNameList(key, enumNames<E>())) {
      out.push_back(*parseEnum<E>(text));
    }
    return out;
  }
  /// The names of a list whose every entry is one of `allowed` (errors list them).
  std::vector<std::string> getNameList(const std::string& key,
                                       const std::vector<std::string>& allowed);
  Vec3 requireVec3(const std::string& key);
  /// [x, y, z] with every entry in [lo, hi].
  Vec3 requireVec3(const std::string& key, double lo, double hi);
  Vec2 requireVec2(const std::string& key);

  /// Throws for every key present in the mapping that was never read.
  void finish() const;

  /// "FILE:LINE: PATH.KEY: message".
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] std::string keyPath(const std::string& key) const;

 private:
  [[nodiscard]] int lineOf(const std::string& key) const;
  void refuseNull(const std::string& key) const;
  double toDouble(const YAML::Node& n, const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  mutable std::set<std::string> read_;
};

/// Parses YAML text that must hold one document (an empty text is a null node). Throws ConfigError
/// "FILE:LINE: ..." for a syntax error (also a ',' where no value can start, on which yaml-cpp
/// 0.7's LoadAll would loop for ever), a second document ("---"), a mapping that has a key twice
/// (yaml-cpp would silently keep the first) or nesting deeper than 64 levels; "FILE:LINE:COLUMN: ..."
/// for more nodes or deeper nesting than inputLimits() allows (input_limits.h), found by an
/// event-only pass before any node is built.
[[nodiscard]] YAML::Node loadYamlDocument(const std::string& text, const std::string& source);

/// Throws ConfigError "FILE:LINE: KEY: ..." unless `value` is valid UTF-8 without control
/// characters (every string read from a file ends up in JSON outputs, which must be UTF-8).
void requirePrintableUtf8(const std::string& value, const std::string& file, const YAML::Node& node,
                          const std::string& key);

/// "FILE:LINE: PATH: message" for a node that is not under a reader (list items).
[[noreturn]] void failAt(const std::string& file, const YAML::Node& node, const std::string& path,
                         const std::string& message);

}  // namespace swarmplan::config
