// Every number on the command line is finite and in range, and seeds are non-negative: NaN,
// infinities, out-of-range values and negative seeds exit 2 with the flag named, before anything
// runs or is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_test_util.h"

namespace swarmplan::testing {
namespace {

void expectRejected(const std::string& args, const std::string& flag) {
  const std::string out = tempDir("cli_numbers");
  const CliResult r = runCli(args + " --out " + out + "/run");
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(flag), std::string::npos) << args << "\n" << r.output;
  EXPECT_FALSE(std::filesystem::exists(out + "/run/summary.json")) << args;
}

TEST(CliNumbers, NonFiniteAndOutOfRangeNumbersAreRejected) {
  const std::string sim = "sim " + sourcePath("configs/scenarios/launch3.yaml");
  expectRejected(sim + " --time-limit-s nan", "--time-limit-s");
  expectRejected(sim + " --time-limit-s inf", "--time-limit-s");
  expectRejected(sim + " --delay-ms nan", "--delay-ms");
  expectRejected(sim + " --delay-ms -5", "--delay-ms");
  expectRejected(sim + " --jitter-ms 1e400", "--jitter-ms");
  expectRejected(sim + " --delay-ms 12abc", "--delay-ms");
  const std::string launch = "launch " + sourcePath("configs/scenarios/launch3.yaml");
  expectRejected(launch + " --kill-agent 1 --kill-after-s nan", "--kill-after-s");
  expectRejected(launch + " --timeout-s nan", "--timeout-s");
}

TEST(CliNumbers, EveryCommandChecksItsNumbers) {
  const std::string scen = sourcePath("configs/scenarios/launch3.yaml");
  expectRejected("agent " + scen + " --id 1.5", "--id");
  expectRejected("agent " + scen + " --id 0 --timeout-s nan", "--timeout-s");
  expectRejected("agent " + scen + " --id 0 --state-rate-hz inf", "--state-rate-hz");
  expectRejected("agent " + scen + " --id 0 --parent-pid -4", "--parent-pid");
  expectRejected("plan " + scen + " --agent nan", "--agent");
  expectRejected("plan " + scen + " --agent -1", "--agent");
  expectRejected("map " + scen + " --px-per-m inf", "--px-per-m");
  const std::string suite = sourcePath("configs/bench/quick.yaml");
  expectRejected("bench " + suite + " --trials nan", "--trials");
  expectRejected("bench " + suite + " --jobs -2", "--jobs");
  expectRejected("launch " + scen + " --kill-agent 0 --kill-after-s -1", "--kill-after-s");
  expectRejected("launch " + scen + " --timeout-s 0", "--timeout-s");
}

TEST(CliNumbers, SeedsAreNonNegativeIntegers) {
  const std::string sim = "sim " + sourcePath("configs/scenarios/launch3.yaml");
  expectRejected(sim + " --seed -1", "--seed");
  expectRejected(sim + " --map-seed -3", "--map-seed");
  expectRejected(sim + " --seed 1.5", "--seed");
}

}  // namespace
}  // namespace swarmplan::testing
