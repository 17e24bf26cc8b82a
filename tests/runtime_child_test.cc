// runtime::ChildProcess hygiene: a child inherits no descriptor of its parent but stdin, stdout
// and stderr (the launcher's DDS sockets must not be shared with its agents).
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "cli_test_util.h"
#include "swarmplan/runtime/child_process.h"
#include "swarmplan/runtime/stop_signal.h"

namespace swarmplan::testing {
namespace {

TEST(ChildProcess, InheritsNoDescriptorButStdio) {
  const std::string dir = tempDir("child_fds");
  // Opened without O_CLOEXEC, as Cyclone DDS opens its sockets.
  const int fd = ::open((dir + "/parent_file").c_str(), O_WRONLY | O_CREAT, 0644);
  ASSERT_GE(fd, 3);
  const std::string script =
      fmt::format("if [ -e /proc/$$/fd/{} ]; then echo leaked; else echo clean; fi", fd);
  runtime::ChildProcess child("/bin/sh", {"-c", script}, dir + "/child.log");
  while (!child.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::close(fd);
  EXPECT_EQ(child.exit()->exit_code, 0);
  std::ifstream in(dir + "/child.log");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "clean\n");
}

TEST(ChildProcess, RunsInItsWorkingDirectoryWithTheGivenEnvironment) {
  // As the launcher starts PX4: its own directory, PX4_* variables on top of the parent's.
  const std::string dir = tempDir("child_env");
  setenv("SWARMPLAN_CHILD_TEST_KEPT", "kept", 1);
  setenv("SWARMPLAN_CHILD_TEST_SET", "parent", 1);
  runtime::ChildProcess child(
      "/bin/sh", {"-c", "echo $(pwd) $SWARMPLAN_CHILD_TEST_KEPT $SWARMPLAN_CHILD_TEST_SET"},
      dir + "/child.log", 0, dir, {"SWARMPLAN_CHILD_TEST_SET=child"});
  while (!child.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(child.exit()->exit_code, 0);
  std::ifstream in(dir + "/child.log");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, std::filesystem::canonical(dir).string() + " kept child");
}

TEST(ChildProcess, ParentDeathSignalReachesTheChild) {
  // An intermediate process starts `sleep 30` with parent_death_signal = SIGTERM and exits at
  // once; this test process, as subreaper, inherits the orphan and sees it end by SIGTERM.
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t mid = fork();
  ASSERT_GE(mid, 0);
  if (mid == 0) {
    runtime::ChildProcess sleeper("/bin/sleep", {"30"}, "", SIGTERM);
    const pid_t p = sleeper.pid();
    if (write(fds[1], &p, sizeof p) != sizeof p) _exit(2);
    // Long enough for the sleeper to reach exec (dying sooner is the race of the next test).
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    _exit(0);  // no destructor: the kernel, not ~ChildProcess, must stop the sleeper
  }
  pid_t sleeper = -1;
  ASSERT_EQ(read(fds[0], &sleeper, sizeof sleeper), static_cast<ssize_t>(sizeof sleeper));
  close(fds[0]);
  close(fds[1]);
  waitpid(mid, nullptr, 0);
  int status = 0;
  pid_t got = 0;
  for (int i = 0; i < 200 && got == 0; ++i) {
    got = waitpid(sleeper, &status, WNOHANG);
    if (got == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (got == 0) {
    kill(sleeper, SIGKILL);
    waitpid(sleeper, nullptr, 0);
  }
  prctl(PR_SET_CHILD_SUBREAPER, 0);
  ASSERT_EQ(got, sleeper) << "the child outlived its parent by 2 s";
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
}

/// In a child process: stopWhenParentDies with a pid that is not the parent (the launcher died
/// before the call) must request the stop at once.
int parentAlreadyGone() {
  if (runtime::stopRequested()) return 3;
  if (runtime::stopWhenParentDies(getppid() + 100000)) return 4;
  return runtime::stopRequested() && runtime::stopSignal() == SIGTERM ? 0 : 5;
}

TEST(ChildProcess, ParentThatDiedBeforePrctlIsNoticed) {
  EXPECT_EXIT(_exit(parentAlreadyGone()), ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace swarmplan::testing
