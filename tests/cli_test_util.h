// Runs the swarmplan executable (apps tests) or a shell command from tests and captures the
// output and exit status; files, temporary directories and source paths for every test.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <map>
#include <string>

namespace swarmplan::testing {

struct CliResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs a shell command line (redirect stderr into stdout yourself to capture both).
inline CliResult runShell(const std::string& cmd) {
  CliResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), pipe) != nullptr) r.output += buf.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

#ifdef SWARMPLAN_CLI
/// The swarmplan executable with `args`. Only the `apps` test group (tests/CMakeLists.txt)
/// defines SWARMPLAN_CLI and builds after the CLI: a module's tests drive its library, not the
/// program above it.
inline CliResult runCli(const std::string& args) {
  return runShell(std::string(SWARMPLAN_CLI) + " " + args + " 2>&1");
}
#endif

/// The whole file at `path` (empty when it cannot be read).
inline std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A fresh, empty temporary directory for one test, named after the checkout it was built from
/// (several worktrees' test runs on one machine share /tmp: without it one run's tempDir
/// emptied another's directory mid-launch, "rename: No such file or directory").
inline std::string tempDir(const std::string& name) {
  const std::size_t tree = std::hash<std::string>{}(SWARMPLAN_SOURCE_DIR) % 1000000;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("swarmplan_test_" + std::to_string(tree) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

/// tempDir(prefix + "_" + the running test's name), made once per test and process: the tests of
/// one file run as parallel processes under ctest, and a directory shared between them was
/// emptied by one while another wrote in it ("cannot open the recording log").
inline std::string testTempDir(const std::string& prefix) {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string key = prefix + "_" + (info != nullptr ? info->name() : "none");
  static std::map<std::string, std::string> dirs;
  auto it = dirs.find(key);
  if (it == dirs.end()) it = dirs.emplace(key, tempDir(key)).first;
  return it->second;
}

inline std::string sourcePath(const std::string& rel) {
  return std::string(SWARMPLAN_SOURCE_DIR) + "/" + rel;
}

}  // namespace swarmplan::testing
