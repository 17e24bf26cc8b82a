// Enforced layers: every file of src/swarmplan/<module>/ includes only its own module and the
// modules its library target may use (the DEPS of swarmplan_module in CMakeLists.txt, closed
// transitively), and every module folder is a library target. See docs/design.md, section 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Graph = std::map<std::string, std::set<std::string>>;

/// "name: dep dep ..." lines written by CMake.
Graph readLayers(const std::string& file) {
  Graph g;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::istringstream deps(line.substr(colon + 1));
    auto& set = g[line.substr(0, colon)];
    for (std::string d; deps >> d;) set.insert(d);
  }
  return g;
}

std::set<std::string> closure(const Graph& g, const std::string& m) {
  std::set<std::string> seen;
  std::vector<std::string> todo{m};
  while (!todo.empty()) {
    const std::string x = todo.back();
    todo.pop_back();
    if (!seen.insert(x).second) continue;
    const auto it = g.find(x);
    if (it != g.end()) todo.insert(todo.end(), it->second.begin(), it->second.end());
  }
  return seen;
}

TEST(Layers, IncludeDirections) {
  const Graph g = readLayers(SWARMPLAN_LAYERS_FILE);
  ASSERT_FALSE(g.empty()) << SWARMPLAN_LAYERS_FILE;
  const fs::path root = fs::path(SWARMPLAN_SOURCE_DIR) / "src" / "swarmplan";
  const std::regex include_re(R"re(#include\s+"swarmplan/([a-z_]+)/)re");
  int files = 0;
  for (const auto& dir : fs::directory_iterator(root)) {
    if (!dir.is_directory()) continue;
    const std::string module = dir.path().filename().string();
    ASSERT_TRUE(g.count(module)) << module << " has no library target (swarmplan_module)";
    const std::set<std::string> allowed = closure(g, module);
    for (const auto& f : fs::directory_iterator(dir.path())) {
      ++files;
      std::ifstream in(f.path());
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        std::smatch m;
        if (std::regex_search(line, m, include_re) && !allowed.count(m[1].str())) {
          ADD_FAILURE() << f.path().string() << ":" << n << ": module '" << module << "' includes '"
                        << m[1].str() << "', which is not among its layers";
        }
      }
    }
  }
  EXPECT_GT(files, 50);
}

TEST(Layers, NoCyclesAndRunDdsApart) {
  const Graph g = readLayers(SWARMPLAN_LAYERS_FILE);
  for (const auto& [m, deps] : g) {
    for (const auto& d : deps) {
      EXPECT_FALSE(closure(g, d).count(m)) << "cycle through " << m << " and " << d;
    }
  }
  // The simulated runs and the DDS runtime share setup/, never each other.
  EXPECT_FALSE(closure(g, "dds").count("run"));
  EXPECT_FALSE(closure(g, "run").count("dds"));
  EXPECT_TRUE(closure(g, "dds").count("setup"));
  EXPECT_TRUE(closure(g, "run").count("setup"));
}

}  // namespace

namespace {

/// The text with comments, preprocessor lines and string/char literals blanked (newlines kept).
std::string stripCommentsAndStrings(const std::string& t) {
  std::string out = t;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const bool line_start = i == 0 || t[i - 1] == '\n';
    if (t.compare(i, 2, "//") == 0 || (line_start && t[i] == '#')) {  // comment, preprocessor
      while (i < t.size() && t[i] != '\n') out[i++] = ' ';
    } else if (t.compare(i, 2, "/*") == 0) {
      for (; i < t.size() && t.compare(i, 2, "*/") != 0; ++i) {
        if (t[i] != '\n') out[i] = ' ';
      }
      if (i < t.size()) out[i] = out[i + 1] = ' ', ++i;
    } else if (t.compare(i, 2, "R\"") == 0) {  // raw string R"d(...)d"
      const std::size_t open = t.find('(', i);
      const std::string close = ")" + t.substr(i + 2, open - i - 2) + "\"";
      const std::size_t end = t.find(close, open);
      for (std::size_t k = i; k < end + close.size() && k < t.size(); ++k) {
        if (t[k] != '\n') out[k] = ' ';
      }
      i = end + close.size() - 1;
    } else if (t[i] == '"' || (t[i] == '\'' && !(i > 0 && std::isxdigit(t[i - 1])))) {
      const char q = t[i];
      out[i] = ' ';
      for (++i; i < t.size() && t[i] != q; ++i) {
        if (t[i] == '\\') out[i++] = ' ';
        if (i < t.size() && t[i] != '\n') out[i] = ' ';
      }
      if (i < t.size()) out[i] = ' ';
    }
  }
  return out;
}

/// Every function body (at namespace scope or inline in a type) longer than max_lines, as
/// "file:line (N lines)". Braces of namespaces and types are transparent; a block whose head
/// (the text since the previous ';', '{' or '}') has a '(' before any '=' is a function.
std::vector<std::string> longFunctions(const fs::path& dir, int max_lines) {
  std::vector<std::string> out;
  const std::regex type_head(
      R"re(^\s*(template\s*<.*>\s*)?(namespace|struct|class|union|enum|extern)\b)re");
  for (const auto& f : fs::recursive_directory_iterator(dir)) {
    const auto ext = f.path().extension();
    if (ext != ".cc" && ext != ".h") continue;
    std::ifstream in(f.path());
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string t = stripCommentsAndStrings(ss.str());
    enum Kind { kTransparent, kFunction, kInner };
    std::vector<std::pair<Kind, int>> stack;  // block kind, start line
    int line = 1;
    std::size_t head_start = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const char c = t[i];
      if (c == '\n') ++line;
      if (c == ';' || c == '}') head_start = i + 1;
      if (c == '{') {
        const bool in_function = std::any_of(stack.begin(), stack.end(),
                                             [](const auto& b) { return b.first != kTransparent; });
        std::string head = t.substr(head_start, i - head_start);
        std::replace(head.begin(), head.end(), '\n', ' ');
        const auto paren = head.find('('), eq = head.find('=');
        Kind k = kInner;
        if (!in_function) {
          if (std::regex_search(head, type_head) && paren == std::string::npos) {
            k = kTransparent;
          } else if (paren != std::string::npos && (eq == std::string::npos || paren < eq)) {
            k = kFunction;
          } else if (paren == std::string::npos && std::regex_search(head, type_head)) {
            k = kTransparent;
          }
        }
        stack.emplace_back(k, line);
        head_start = i + 1;
      } else if (c == '}' && !stack.empty()) {
        const auto [k, start] = stack.back();
        stack.pop_back();
        if (k == kFunction && line - start + 1 > max_lines) {
          out.push_back(f.path().string() + ":" + std::to_string(start) + " (" +
                        std::to_string(line - start + 1) + " lines)");
        }
      }
    }
  }
  return out;
}

TEST(Layers, NoFunctionOver120Lines) {
  for (const char* sub : {"src", "apps"}) {
    for (const auto& f : longFunctions(fs::path(SWARMPLAN_SOURCE_DIR) / sub, 120)) {
      ADD_FAILURE() << f;
    }
  }
}

}  // namespace
