// DDS transport between two processes over loopback: this test binary spawns itself running the
// disabled DdsChild.DISABLED_EchoPeer, which echoes every trajectory it receives.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "dds_test_util.h"
#include "swarmplan/dds/clock.h"
#include "swarmplan/dds/dds_transport.h"

extern char** environ;

namespace swarmplan::dds {
namespace {

using swarmplan::testing::sampleMsg;
using swarmplan::testing::useLoopbackDomain;
using swarmplan::testing::waitFor;
using Kind = traj::TrajectoryMsg::Kind;

constexpr int kParentId = 1;
constexpr int kChildId = 2;
constexpr int kMessages = 20;

/// The child: echoes as agent kChildId until agent kParentId's state says done (or 8 s pass).
TEST(DdsChild, DISABLED_EchoPeer) {
  if (std::getenv("SWARMPLAN_DDS_TEST_DOMAIN") == nullptr) GTEST_SKIP() << "run by DdsProcess";
  const int domain = useLoopbackDomain();
  Participant participant(ParticipantOptions{.domain_id = domain});
  DdsTransport t(participant, DdsTransportOptions{.agent_id = kChildId});
  ASSERT_TRUE(waitFor([&] { return t.matchedReaders() >= 1; }, 5.0));
  const double deadline = steadyClockS() + 8.0;
  while (steadyClockS() < deadline) {
    t.waitForData(0.05);
    for (traj::TrajectoryMsg m : t.poll(steadyClockS())) {
      m.agent_id = kChildId;
      t.publish(steadyClockS(), m);
    }
    for (const DroneStateMsg& s : t.pollStates(steadyClockS())) {
      if (s.agent_id == kParentId && s.status == DroneStateMsg::Status::kDone) return;
    }
  }
  FAIL() << "no stop from the parent";
}

TEST(DdsProcess, RoundTripBetweenTwoProcesses) {
  const int domain = useLoopbackDomain();
  setenv("SWARMPLAN_DDS_TEST_DOMAIN", std::to_string(domain).c_str(), 1);
  Participant participant(ParticipantOptions{.domain_id = domain});
  DdsTransport t(participant, DdsTransportOptions{.agent_id = kParentId});

  std::string exe = "/proc/self/exe";
  std::string filter = "--gtest_filter=DdsChild.DISABLED_EchoPeer";
  std::string disabled = "--gtest_also_run_disabled_tests";
  std::vector<char*> argv = {exe.data(), filter.data(), disabled.data(), nullptr};
  pid_t child = -1;
  ASSERT_EQ(posix_spawn(&child, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);

  const bool peer_found =
      waitFor([&] { return t.matchedReaders() >= 1 && t.matchedWriters() >= 1; }, 5.0);
  std::vector<traj::TrajectoryMsg> sent, echoed;
  if (peer_found) {
    for (int i = 1; i <= kMessages; ++i) {
      sent.push_back(sampleMsg(kParentId, static_cast<std::uint64_t>(i),
                               i % 2 ? Kind::kNew : Kind::kCommitted, steadyClockS()));
      t.publish(steadyClockS(), sent.back());
      const double deadline = steadyClockS() + 3.0;
      while (echoed.size() < sent.size() && steadyClockS() < deadline) {
        t.waitForData(0.05);
        for (auto& m : t.poll(steadyClockS())) echoed.push_back(std::move(m));
      }
    }
  }
  // Stop the child (best effort: repeat until it exits), never leave it behind.
  int status = -1;
  DroneStateMsg stop;
  stop.agent_id = kParentId;
  stop.status = DroneStateMsg::Status::kDone;
  const bool exited = waitFor(
      [&] {
        t.publishState(steadyClockS(), stop);
        return waitpid(child, &status, WNOHANG) == child;
      },
      10.0);
  if (!exited) {
    kill(child, SIGKILL);
    waitpid(child, &status, 0);
  }
  ASSERT_TRUE(peer_found) << "the child process was not discovered";
  ASSERT_TRUE(exited) << "the child did not stop";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child status " << status;
  ASSERT_EQ(echoed.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    traj::TrajectoryMsg expected = sent[i];
    expected.agent_id = kChildId;
    EXPECT_EQ(echoed[i], expected) << "message " << i;
  }
  EXPECT_EQ(t.counters().rejected(), 0u);
  EXPECT_EQ(t.trajectoryLatency().count, static_cast<std::uint64_t>(kMessages));
}

}  // namespace
}  // namespace swarmplan::dds
