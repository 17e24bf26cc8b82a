// Outputs on a full disk: the command fails at once (exit 1) naming the file and the system's
// reason, and leaves no 0-byte, truncated or temporary file that looks like a result.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "cli_test_util.h"

namespace swarmplan::testing {
namespace {

namespace fs = std::filesystem;

/// Runs the CLI under bash with a file size limit of `limit_kb` (writes beyond it fail with
/// EFBIG, SIGXFSZ ignored: what a full disk looks like to the program).
CliResult runCliWithFileLimit(const std::string& args, int limit_kb) {
  return runShell("bash -c \"trap '' XFSZ; ulimit -f " + std::to_string(limit_kb) + "; exec " +
                  SWARMPLAN_CLI + " " + args + "\" 2>&1");
}

std::vector<std::string> filesIn(const std::string& dir) {
  std::vector<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  return names;
}

TEST(OutputFiles, SimOnAFullDiskFailsAtOnceAndLeavesNoResult) {
  const std::string out = tempDir("output_full_sim");
  const CliResult r = runCliWithFileLimit(
      "sim " + sourcePath("configs/scenarios/launch3.yaml") + " --out " + out + " --quiet", 40);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("cannot write " + out + "/"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
  // No summary.json, no truncated states.csv, no temporary file: nothing at all.
  EXPECT_EQ(filesIn(out), std::vector<std::string>{}) << r.output;
}

TEST(OutputFiles, ViewToAFullDeviceNamesItAndTheReason) {
  const std::string out = tempDir("output_full_view");
  const CliResult sim =
      runCli("sim " + sourcePath("configs/scenarios/launch3.yaml") + " --out " + out + " --quiet");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const CliResult r = runCli("view " + out + " --out /dev/full");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("cannot write /dev/full: No space left on device"), std::string::npos)
      << r.output;
  // map.json larger than the limit: reported with its path, and not left truncated.
  const std::string dir2 = tempDir("output_full_summary");
  const CliResult m = runCliWithFileLimit(
      "map " + sourcePath("configs/scenarios/paper_table1.yaml") + " --out " + dir2, 8);
  EXPECT_EQ(m.exit_code, 1) << m.output;
  EXPECT_NE(m.output.find("cannot write " + dir2 + "/map.json: File too large"), std::string::npos)
      << m.output;
  EXPECT_EQ(filesIn(dir2), std::vector<std::string>{}) << m.output;
}

TEST(OutputFiles, UnwritableOutputDirectoryIsReported) {
  const std::string dir = tempDir("output_unwritable");
  // A regular file where the output directory should be (root ignores permission bits).
  {
    std::FILE* f = std::fopen((dir + "/file").c_str(), "w");
    std::fclose(f);
  }
  const CliResult r =
      runCli("sim " + sourcePath("configs/scenarios/launch3.yaml") + " --out " + dir + "/file/run");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(dir + "/file/run"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace swarmplan::testing
