// Outputs are written atomically (common/atomic_file.h): complete or absent, every failed write
// reported with the path and the errno text, no temporary file left behind.
#include "swarmplan/common/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_test_util.h"

namespace swarmplan::testing {
namespace {

namespace fs = std::filesystem;

using testing::readAll;

/// The names in dir (hidden temporaries included).
std::vector<std::string> listDir(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

TEST(AtomicFile, CommitRenamesIntoPlaceAndLeavesNoTemporary) {
  const std::string dir = tempDir("atomic_commit");
  const std::string target = dir + "/summary.json";
  {
    AtomicFile f(target);
    f.stream() << "{\"a\": 1}\n";
    EXPECT_FALSE(fs::exists(target)) << "nothing at the target before commit";
    EXPECT_TRUE(fs::exists(f.tempPath()));
    EXPECT_EQ(fs::path(f.tempPath()).parent_path(), fs::path(dir)) << "same directory: rename";
    f.commit();
  }
  EXPECT_EQ(readAll(target), "{\"a\": 1}\n");
  EXPECT_EQ(listDir(dir), std::vector<std::string>{"summary.json"});
  // Replacing an existing file: the old content stays until the new one is complete.
  writeFileAtomically(target, std::string(200000, 'x'));
  EXPECT_EQ(readAll(target).size(), 200000u);
  EXPECT_EQ(listDir(dir).size(), 1u);
}

TEST(AtomicFile, WithoutCommitNothingIsLeft) {
  const std::string dir = tempDir("atomic_abandon");
  {
    AtomicFile f(dir + "/states.csv");
    f.write("t,agent\n");
  }
  EXPECT_TRUE(listDir(dir).empty());
  writeFileAtomically(dir + "/keep.txt", "old\n");
  {
    AtomicFile f(dir + "/keep.txt");
    f.write("new, unfinished");
  }
  EXPECT_EQ(readAll(dir + "/keep.txt"), "old\n") << "an abandoned write keeps the old file";
}

TEST(AtomicFile, DiskFullIsReportedWithPathAndErrno) {
  // /dev/full: every write fails with ENOSPC. It is not a regular file, so it is written in
  // place; the error must name it and the system's reason.
  AtomicFile f("/dev/full");
  f.stream() << std::string(100, 'x');  // buffered
  try {
    f.commit();
    FAIL() << "commit to /dev/full succeeded";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  AtomicFile g("/dev/full");
  EXPECT_THROW(g.write(std::string(1 << 20, 'y')), IoError) << "a large write fails at once";
}

/// In a child process: writes states.csv beyond an 8 KiB RLIMIT_FSIZE (writes fail with EFBIG,
/// as on a full disk); 0 when the error names the file and the reason and nothing is left.
int writeBeyondFileSizeLimit(const std::string& dir) {
  signal(SIGXFSZ, SIG_IGN);
  rlimit lim{};
  lim.rlim_cur = lim.rlim_max = 8192;
  setrlimit(RLIMIT_FSIZE, &lim);
  int code = 0;
  try {
    AtomicFile f(dir + "/states.csv");
    for (int i = 0; i < 1000; ++i) {
      f.stream() << "0.000,1,2.0,3.0,4.0,5.0,6.0,7.0\n";
      f.check();
    }
    f.commit();
    code = 3;  // should have failed
  } catch (const IoError& e) {
    const std::string m = e.what();
    if (m.find(dir + "/states.csv") == std::string::npos) code = 4;
    if (m.find("File too large") == std::string::npos) code = 5;
  }
  if (!fs::is_empty(dir)) code = 6;  // neither the target nor the temporary
  return code;
}

TEST(AtomicFile, FileSizeLimitLeavesNoTargetAndNoTemporary) {
  // A full disk for a regular file: RLIMIT_FSIZE makes writes beyond 8 KiB fail (EFBIG), in a
  // child so the limit does not reach the other tests.
  const std::string dir = tempDir("atomic_full");
  EXPECT_EXIT(_exit(writeBeyondFileSizeLimit(dir)), ::testing::ExitedWithCode(0), "");
}

TEST(AtomicFile, MissingDirectoryIsAnIoError) {
  try {
    writeFileAtomically("/nonexistent_dir_swarmplan/x.json", "{}");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_swarmplan/x.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos);
  }
}

}  // namespace
}  // namespace swarmplan::testing
