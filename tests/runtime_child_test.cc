// runtime::ChildProcess hygiene: a child inherits no descriptor of its parent but stdin, stdout
// and stderr (the launcher's DDS sockets must not be shared with its agents).
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "cli_test_util.h"
#include "swarmplan/runtime/child_process.h"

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

}  // namespace
}  // namespace swarmplan::testing
