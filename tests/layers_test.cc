// Enforced layers: every file of src/swarmplan/<module>/ includes only its own module and the
// modules its library target may use (the DEPS of swarmplan_module in CMakeLists.txt, closed
// transitively), and every module folder is a library target. See docs/design.md, section 1.
// The tests too: each tests/*_test.cc includes only the layers of its test group's module (the
// table of tests/CMakeLists.txt) and sits in the lowest group that can hold it.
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

/// The src/swarmplan/ folders that tests/`file` includes, directly or through the tests/*.h
/// helpers it includes (transitively), each with the "tests/file:line" of one include.
void testIncludes(const fs::path& dir, const std::string& file,
                  std::map<std::string, std::string>& folders, std::set<std::string>& seen) {
  if (!seen.insert(file).second) return;
  static const std::regex module_re(R"re(^\s*#\s*include\s+"swarmplan/([a-z_]+)/)re");
  static const std::regex helper_re(R"re(^\s*#\s*include\s+"([A-Za-z0-9_]+\.h)")re");
  std::ifstream in(dir / file);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::smatch m;
    if (std::regex_search(line, m, module_re)) {
      folders.emplace(m[1].str(), "tests/" + file + ":" + std::to_string(n));
    } else if (std::regex_search(line, m, helper_re) && fs::exists(dir / m[1].str())) {
      testIncludes(dir, m[1].str(), folders, seen);
    }
  }
}

std::map<std::string, std::string> testIncludes(const std::string& file) {
  std::map<std::string, std::string> folders;
  std::set<std::string> seen;
  testIncludes(fs::path(SWARMPLAN_SOURCE_DIR) / "tests", file, folders, seen);
  return folders;
}

/// The modules a test group may include: its module's closure, every module for apps.
std::set<std::string> groupLayers(const Graph& layers, const std::string& group) {
  if (group != "apps") return closure(layers, group);
  std::set<std::string> all;
  for (const auto& [m, deps] : layers) all.insert(m);
  return all;
}

/// The test groups, "group: file file ..." lines written by tests/CMakeLists.txt.
Graph readTestGroups() {
  const Graph groups = readLayers(SWARMPLAN_TEST_GROUPS_FILE);
  EXPECT_FALSE(groups.empty()) << SWARMPLAN_TEST_GROUPS_FILE;
  return groups;
}

// The tests obey the layers too: a test file (with its helpers) includes only folders of its
// group's module closure, and every tests/*_test.cc is in exactly one group.
TEST(Layers, TestIncludeDirections) {
  const Graph layers = readLayers(SWARMPLAN_LAYERS_FILE);
  const Graph groups = readTestGroups();
  std::map<std::string, int> listed;
  for (const auto& [group, files] : groups) {
    if (group != "apps" && !layers.count(group)) {
      ADD_FAILURE() << "test group '" << group << "' is neither a module nor apps";
      continue;
    }
    const std::set<std::string> allowed = groupLayers(layers, group);
    for (const auto& file : files) {
      ++listed[file];
      for (const auto& [folder, where] : testIncludes(file)) {
        if (allowed.count(folder)) continue;
        ADD_FAILURE() << where << ": the test group '" << group << "' includes '" << folder
                      << "', which is not among its layers: move the file to the group of a "
                         "module whose layers contain '"
                      << folder << "' in tests/CMakeLists.txt, or split the file";
      }
    }
  }
  int files = 0;
  for (const auto& f : fs::directory_iterator(fs::path(SWARMPLAN_SOURCE_DIR) / "tests")) {
    const std::string name = f.path().filename().string();
    if (name.size() < 8 || name.substr(name.size() - 8) != "_test.cc") continue;
    ++files;
    EXPECT_EQ(listed[name], 1) << "tests/" << name << " must be in exactly one test group";
  }
  EXPECT_GT(files, 50);
}

// ... and sits in the lowest group that can hold it: no module below its group has every folder
// it includes in its layers. apps tests are exempt when they run the CLI (testing::runCli or
// SWARMPLAN_CLI), which no module's tests may.
TEST(Layers, TestsSitInTheirLowestModule) {
  const Graph layers = readLayers(SWARMPLAN_LAYERS_FILE);
  const fs::path dir = fs::path(SWARMPLAN_SOURCE_DIR) / "tests";
  for (const auto& [group, files] : readTestGroups()) {
    if (group != "apps" && !layers.count(group)) continue;  // TestIncludeDirections reports it
    for (const auto& file : files) {
      if (group == "apps") {
        std::ifstream in(dir / file);
        std::stringstream text;
        text << in.rdbuf();
        const std::string t = text.str();
        if (t.find("runCli") != std::string::npos || t.find("SWARMPLAN_CLI") != std::string::npos) {
          continue;
        }
      }
      const auto needed = testIncludes(file);
      std::string lowest;
      std::size_t lowest_size = 0;
      for (const auto& m : groupLayers(layers, group)) {
        if (m == group) continue;
        const std::set<std::string> c = closure(layers, m);
        const bool holds = std::all_of(needed.begin(), needed.end(),
                                       [&](const auto& f) { return c.count(f.first) > 0; });
        if (holds && (lowest.empty() || c.size() < lowest_size)) {
          lowest = m;
          lowest_size = c.size();
        }
      }
      EXPECT_TRUE(lowest.empty()) << "tests/" << file << " is in the test group '" << group
                                  << "' but includes only folders of '" << lowest
                                  << "': move it there in tests/CMakeLists.txt";
    }
  }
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
