// loadYamlDocument (yaml_reader.h): one YAML document, with the input limits of input_limits.h
// checked by an event-only pass before any node is built, and every mapping's keys unique.
#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <string_view>
#include <vector>

#include "swarmplan/config/input_limits.h"
#include "swarmplan/config/yaml_reader.h"

namespace swarmplan::config {
namespace {

constexpr int kMaxDepth = 64;

/// Line (1-based) of the "---" that starts the second document, 0 if none is found.
int secondDocumentLine(const std::string& text) {
  int line = 0;
  bool content_seen = false;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view l(text.data() + pos, end - pos);
    ++line;
    const bool marker = l.starts_with("---") && (l.size() == 3 || l[3] == ' ' || l[3] == '\r');
    if (marker && content_seen) return line;
    const std::size_t first = l.find_first_not_of(" \t\r");
    if (marker || (first != std::string_view::npos && l[first] != '#' && !l.starts_with("%"))) {
      content_seen = true;
    }
    pos = end + 1;
  }
  return 0;
}

std::string childPath(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

/// Every mapping under `n` has each key once.
void checkUniqueKeys(const YAML::Node& n, const std::string& file, const std::string& path,
                     int depth, std::uint64_t& visited) {
  if (++visited > inputLimits().max_nodes) {
    failAt(file, n, path.empty() ? "(top level)" : path,
           fmt::format("expands to more than {} YAML nodes (allowed: at most {}; aliases of "
                       "aliases?)",
                       inputLimits().max_nodes, inputLimits().max_nodes));
  }
  if (depth > kMaxDepth) {
    failAt(file, n, path.empty() ? "(top level)" : path,
           fmt::format("nested deeper than {} levels (allowed: at most {}; a recursive alias?)",
                       kMaxDepth, kMaxDepth));
  }
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      checkUniqueKeys(n[i], file, fmt::format("{}[{}]", path, i), depth + 1, visited);
    }
    return;
  }
  if (!n.IsMap()) return;
  std::map<std::string, int> seen;  // key -> line of its first occurrence
  for (const auto& kv : n) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
    const int line = kv.first.Mark().line + 1;
    if (kv.first.IsScalar()) {
      const auto [it, fresh] = seen.emplace(key, line);
      if (!fresh) {
        throw ConfigError(fmt::format(
            "{}:{}: {}: duplicate key (first at line {}; allowed: each key once per mapping)", file,
            line, childPath(path, key), it->second));
      }
    }
    checkUniqueKeys(kv.second, file, childPath(path, key), depth + 1, visited);
  }
}

/// Records where each document starts, and counts the nodes and the nesting depth of the text as
/// the parser reports them (no node is allocated): more than inputLimits().max_nodes nodes, or
/// lists and mappings nested deeper than max_depth, end the parse with "FILE:LINE:COLUMN: ...".
/// loadYamlDocument counts the documents with it.
class DocumentStarts : public YAML::EventHandler {
 public:
  DocumentStarts(std::vector<YAML::Mark>* starts, const std::string& source)
      : starts_(starts), source_(source), limits_(inputLimits()) {}
  void OnDocumentStart(const YAML::Mark& mark) override { starts_->push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    open(m);
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    open(m);
  }
  void OnMapEnd() override { --depth_; }

 private:
  void node(const YAML::Mark& m) {
    if (++nodes_ > limits_.max_nodes) {
      throw ConfigError(fmt::format(
          "{}:{}:{}: more than {} YAML nodes (allowed: at most {} scalars, lists and mappings "
          "in one file)",
          source_, m.line + 1, m.column + 1, limits_.max_nodes, limits_.max_nodes));
    }
  }
  void open(const YAML::Mark& m) {
    node(m);
    if (++depth_ > limits_.max_depth) {
      throw ConfigError(fmt::format(
          "{}:{}:{}: nested deeper than {} levels (allowed: at most {} levels of lists and "
          "mappings)",
          source_, m.line + 1, m.column + 1, limits_.max_depth, limits_.max_depth));
    }
  }

  std::vector<YAML::Mark>* starts_;
  const std::string& source_;
  const InputLimits& limits_;
  std::uint64_t nodes_ = 0;
  int depth_ = 0;
};

}  // namespace

YAML::Node loadYamlDocument(const std::string& text, const std::string& source) {
  // Not YAML::LoadAll: yaml-cpp 0.7 (Debian 12) loops there for ever, a null document per turn
  // and memory without bound, when a document stops at a token that no node can start with (a
  // ',', ']' or '}' outside a flow collection, e.g. "a: [1]\n, b"): HandleNextDocument then
  // returns true without consuming anything (fixed upstream in yaml-cpp PR #1319). So the
  // documents are counted by a parser of our own, at most three calls, and the first one is
  // loaded by YAML::Load (one call).
  std::vector<YAML::Mark> starts;  // where each document the parser reported starts
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentStarts handler(&starts, source);
    while (starts.size() < 3 && parser.HandleNextDocument(handler)) {
      // A document that starts where the one before it started consumed nothing: the parser is
      // stuck on that token and would report it as a null document for ever.
      const std::size_t n = starts.size();
      if (n >= 2 && starts[n - 1].pos == starts[n - 2].pos) {
        const YAML::Mark& m = starts[n - 1];
        const std::size_t pos = static_cast<std::size_t>(std::max(0, m.pos));
        const std::string what =
            pos < text.size() ? fmt::format("'{}'", text.substr(pos, 1)) : "end of input";
        throw ConfigError(fmt::format(
            "{}:{}: YAML syntax error: unexpected {} at column {} (no value starts with it here)",
            source, m.line + 1, what, m.column + 1));
      }
    }
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}:{}: YAML syntax error: {}", source, e.mark.line + 1, e.msg));
  }
  if (starts.empty()) return YAML::Node(YAML::NodeType::Null);
  if (starts.size() > 1) {
    int line = secondDocumentLine(text);
    if (line == 0) line = starts[1].line + 1;
    throw ConfigError(
        fmt::format("{}:{}: a second YAML document starts here (allowed: one document per file)",
                    source, line));
  }
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {  // not expected: the same text parsed above
    throw ConfigError(fmt::format("{}:{}: YAML syntax error: {}", source, e.mark.line + 1, e.msg));
  }
  std::uint64_t visited = 0;
  checkUniqueKeys(doc, source, "", 0, visited);
  return doc;
}

}  // namespace swarmplan::config
