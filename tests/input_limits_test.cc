// Bounded input (config/input_limits.h): the size cap is checked before a byte is parsed, the
// node cap and the nesting depth by an event-only pass with line and column, an allocation
// failure while reading is a ConfigError, a null value and a directory have their own messages,
// and the vehicle's physical parameters are refused outside what the simulated body can fly.
#include "swarmplan/config/input_limits.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_test_util.h"
#include "scenario_text.h"
#include "swarmplan/config/scenario_loader.h"
#include "test_scale.h"

namespace swarmplan::config {
namespace {

namespace fs = std::filesystem;

/// Restores the process-wide limits when a test changed them.
struct LimitsGuard {
  InputLimits saved = inputLimits();
  ~LimitsGuard() { inputLimits() = saved; }
};

std::string tempFile(const std::string& name, const std::string& text) {
  const std::string dir = swarmplan::testing::testTempDir("input_limits");
  const fs::path p = fs::path(dir) / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

std::string loadError(const std::string& path) {
  try {
    (void)loadScenario(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for " << path;
  return "";
}

std::string parseError(const std::string& yaml) {
  try {
    (void)parseScenario(yaml, "bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << yaml;
  return "";
}

TEST(InputLimits, SizeCapIsCheckedBeforeParsing) {
  const LimitsGuard guard;
  inputLimits() = InputLimits::forMaxBytes(1000);
  // Not even YAML: the size is refused before any parser sees it.
  const std::string path = tempFile("big.yaml", std::string(1001, '['));
  EXPECT_EQ(loadError(path), path +
                                 ": 1001 bytes is over the input size cap of 1000 bytes (allowed: "
                                 "at most 0 MiB; raise it with --max-input-mb)");
  // At the cap it is read and parsed (and then refused for what it says).
  const std::string at = tempFile("at.yaml", "name: x\n" + std::string(992, '#'));
  EXPECT_NE(loadError(at).find("agents: at least one agent is required"), std::string::npos);
  inputLimits() = InputLimits::forMaxBytes(1 << 20);
  EXPECT_NE(loadError(path).find(":1:"), std::string::npos);  // parsed now: too deep
  EXPECT_NE(loadError(path).find("nested deeper than 64 levels"), std::string::npos);
}

TEST(InputLimits, DirectoryHasItsOwnMessage) {
  const std::string dir = fs::temp_directory_path().string();
  EXPECT_EQ(loadError(dir), dir + ": is a directory (expected a scenario YAML file)");
  EXPECT_EQ(loadError("/nonexistent/s.yaml"), "/nonexistent/s.yaml: cannot open the scenario file");
}

TEST(InputLimits, NodeCapNamesLineAndColumn) {
  const LimitsGuard guard;
  inputLimits().max_nodes = 50;
  std::string list = "a: [";
  for (int i = 0; i < 60; ++i) list += "1, ";
  list += "1]\n";
  // The 51st node: the map, the key a, the list, then the 48th scalar at column 5 + 3 * 47.
  EXPECT_EQ(parseError(list),
            "bad.yaml:1:146: more than 50 YAML nodes (allowed: at most 50 scalars, lists and "
            "mappings in one file)");
  inputLimits().max_nodes = 1000;
  EXPECT_EQ(parseError(list).find("YAML nodes"), std::string::npos);  // under the cap: parsed
}

TEST(InputLimits, DeepNestingNamesLineAndColumn) {
  // The top-level mapping is level 1, so the 64th '[' (column 6 + 64) opens level 65.
  const std::string deep = "name: x\nlist: " + std::string(100000, '[') + std::string(100000, ']');
  EXPECT_EQ(parseError(deep),
            "bad.yaml:2:70: nested deeper than 64 levels (allowed: at most 64 levels of lists and "
            "mappings)");
}

TEST(InputLimits, AliasesCannotExpandPastTheNodeCap) {
  const LimitsGuard guard;
  inputLimits().max_nodes = 10000;
  // Nine levels of nine aliases: 9^9 nodes once expanded, a few hundred bytes of text.
  std::string yaml = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i < 9; ++i) {
    yaml += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 9; ++k) yaml += (k ? ", *a" : "*a") + std::to_string(i - 1);
    yaml += "]\n";
  }
  EXPECT_NE(parseError(yaml).find("expands to more than 10000 YAML nodes"), std::string::npos);
}

TEST(InputLimits, NullIsAnErrorNamingTheKey) {
  const std::string& base = testing::kTwoDrones;
  EXPECT_EQ(parseError(base + "vehicle: null\n"),
            "bad.yaml:7: vehicle: is null, it has no value (allowed: a value, or leave the key out "
            "for its default)");
  EXPECT_EQ(parseError(base + "vehicle:\n  radius_m:\n"),
            "bad.yaml:8: vehicle.radius_m: is null, it has no value (allowed: a value, or leave "
            "the key out for its default)");
  EXPECT_NE(parseError(base + "network: {delay_ms: ~}\n").find("network.delay_ms: is null"),
            std::string::npos);
  EXPECT_NE(parseError(base + "planner: {candidates: null}\n").find("planner.candidates: is null"),
            std::string::npos);
  EXPECT_NE(parseError("agents: null\n").find("agents: is null"), std::string::npos);
}

TEST(InputLimits, VehicleInertiaAndMassHaveTheirRanges) {
  const std::string& base = testing::kTwoDrones;
  const auto vehicle = [&](const std::string& body) { return base + "vehicle: {" + body + "}\n"; };
  EXPECT_NE(parseError(vehicle("inertia_kgm2: [1e300, 1e300, 1e300]"))
                .find("vehicle.inertia_kgm2: [1e+300, 1e+300, 1e+300] has an entry out of range "
                      "(allowed: every entry in [1e-05, 0.02])"),
            std::string::npos);
  EXPECT_NE(parseError(vehicle("inertia_kgm2: [1e-9, 0.002, 0.002]")).find("out of range"),
            std::string::npos);
  EXPECT_NE(parseError(vehicle("inertia_kgm2: [0.001, 0.001, 0.01]"))
                .find("entry 2 is larger than the sum of the other two"),
            std::string::npos);
  EXPECT_NE(parseError(vehicle("mass_kg: 100")).find("vehicle.mass_kg: 100 is out of range"),
            std::string::npos);
  EXPECT_NE(parseError(vehicle("mass_kg: 2.4, a_max_mps2: 3"))
                .find("vehicle.a_max_mps2: a_max_mps2 = 3 m/s^2 with mass_kg = 2.4 kg needs"),
            std::string::npos);
  // The shipped body and the ends of the ranges load.
  for (const std::string ok : {"inertia_kgm2: [0.0025, 0.0021, 0.0043]",
                               "inertia_kgm2: [1e-5, 1e-5, 1e-5]",
                               "inertia_kgm2: [0.02, 0.02, 0.02]", "mass_kg: 2.0"}) {
    EXPECT_NO_THROW((void)parseScenario(vehicle(ok), "ok.yaml")) << ok;
  }
}

TEST(InputLimits, OutOfMemoryWhileReadingIsAConfigError) {
  if (swarmplan::testing::smallScale()) {
    GTEST_SKIP() << "an address-space limit and the sanitizers' shadow memory do not mix";
  }
  // A list under the raised caps that needs ~470 MB of nodes, read with 200 MB of address space
  // to spare: yaml-cpp's allocation fails and the loader reports it as the input's fault.
  std::string list = "name: x\nbig: [";
  for (int i = 0; i < 1000000; ++i) list += "1,";
  list += "1]\n";
  const std::string path = tempFile("oom.yaml", list);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    inputLimits() = InputLimits::forMaxBytes(1ULL << 30);
    std::ifstream statm("/proc/self/statm");
    long pages = 0;
    statm >> pages;
    const rlim_t limit = static_cast<rlim_t>(pages) * sysconf(_SC_PAGESIZE) + (200ULL << 20);
    const rlimit rl{limit, limit};
    setrlimit(RLIMIT_AS, &rl);
    int code = 3;
    try {
      (void)loadScenario(path);
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      code = msg == path + ": out of memory while reading the scenario file (allowed: inputs that "
                           "fit in memory; the input size cap is 1024 MiB, --max-input-mb)"
                 ? 0
                 : 4;
    } catch (...) {
      code = 5;
    }
    _exit(code);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 0) << "3: loaded, 4: another message, 5: another exception";
}

}  // namespace
}  // namespace swarmplan::config
