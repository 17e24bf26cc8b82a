// The launcher's write-ahead log (runtime/recording_log.h) and the drones' exit codes
// (runtime/drone_outcome.h): what a killed launcher leaves is read back up to its last flush, a
// torn last line is counted and skipped, and every way short of the goal has its own code.
#include "swarmplan/runtime/recording_log.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_test_util.h"
#include "swarmplan/runtime/drone_outcome.h"

namespace swarmplan::runtime {
namespace {

std::string logPath(const std::string& name) {
  const std::string dir = swarmplan::testing::testTempDir("recording_log");
  return dir + "/" + name;
}

TEST(RecordingLog, RoundTripsStatesTrajectoriesAndTheLastCounters) {
  const std::string path = logPath("roundtrip.log");
  {
    RecordingLogWriter w(path);
    w.state({2, 1.25, Vec3(1, 2, 3), Vec3(0.5, -0.25, 0), 1});
    w.trajectory({{"agent", 2}, {"seq", 7}});
    w.counters({{"states", 1}});
    w.state({0, 1.5, Vec3(-1, 0, 1), Vec3::Zero(), 2});
    w.counters({{"states", 2}});
    EXPECT_TRUE(w.error().empty());
  }
  const RecordingLog log = readRecordingLog(path);
  ASSERT_EQ(log.states.size(), 2u);
  EXPECT_EQ(log.states[0].id, 2);
  EXPECT_DOUBLE_EQ(log.states[0].stamp_s, 1.25);
  EXPECT_EQ(log.states[0].position, Vec3(1, 2, 3));
  EXPECT_EQ(log.states[0].velocity, Vec3(0.5, -0.25, 0));
  EXPECT_EQ(log.states[1].status, 2);
  ASSERT_EQ(log.trajectories.size(), 1u);
  EXPECT_EQ(log.trajectories[0]["seq"], 7);
  EXPECT_EQ(log.counters["states"], 2);
  EXPECT_EQ(log.lines, 5u);
  EXPECT_EQ(log.bad_lines, 0u);
}

TEST(RecordingLog, FlushedLinesAreOnDiskWhileTheWriterLives) {
  const std::string path = logPath("killed.log");
  {
    // Read while the writer is still open (what a SIGKILL at this instant leaves): the lines
    // of the last flush are there, the later ones may not be yet.
    RecordingLogWriter w(path, 0.5);
    w.state({1, 0.5, Vec3(1, 1, 1), Vec3::Zero(), 1});
    w.flushIfDue(1.0);
    EXPECT_EQ(readRecordingLog(path).states.size(), 1u);
    w.state({1, 0.6, Vec3(1, 1, 1), Vec3::Zero(), 1});
    w.flushIfDue(1.2);  // not due: 0.2 s after the last flush
    EXPECT_EQ(readRecordingLog(path).states.size(), 1u);
    w.flushIfDue(1.5);
    EXPECT_EQ(readRecordingLog(path).states.size(), 2u);
  }
  {
    std::ofstream torn(path, std::ios::app);  // what a kill in the middle of a line leaves
    torn << "{\"s\":[1,0.7,1,";
  }
  const RecordingLog log = readRecordingLog(path);
  EXPECT_EQ(log.states.size(), 2u);
  EXPECT_EQ(log.bad_lines, 1u);
  EXPECT_THROW((void)readRecordingLog(logPath("missing.log")), std::runtime_error);
}

TEST(DroneOutcome, EveryWayShortOfTheGoalHasItsOwnCode) {
  EXPECT_EQ(exitCode(DroneOutcome::kReachedGoal), 0);
  EXPECT_EQ(exitCode(DroneOutcome::kTimeout), 3);
  EXPECT_EQ(exitCode(DroneOutcome::kBlocked), 4);
  EXPECT_EQ(exitCode(DroneOutcome::kStopped, 15), 143);
  EXPECT_EQ(describeAgentExit(0, 0), "reached_goal");
  EXPECT_EQ(describeAgentExit(3, 0), "timeout");
  EXPECT_EQ(describeAgentExit(4, 0), "blocked");
  EXPECT_EQ(describeAgentExit(143, 0), "stopped by signal 15");
  EXPECT_EQ(describeAgentExit(-1, 9), "killed by signal 9");
  EXPECT_EQ(describeAgentExit(1, 0), "error (exit 1)");
  EXPECT_EQ(describeAgentExit(2, 0), "bad input (exit 2)");
  EXPECT_EQ(describeAgentExit(42, 0), "exit 42");
  for (const DroneOutcome o : {DroneOutcome::kReachedGoal, DroneOutcome::kTimeout,
                               DroneOutcome::kBlocked, DroneOutcome::kStopped}) {
    EXPECT_EQ(parseDroneOutcome(toString(o)), o);
  }
  EXPECT_FALSE(parseDroneOutcome("home").has_value());
}

}  // namespace
}  // namespace swarmplan::runtime
