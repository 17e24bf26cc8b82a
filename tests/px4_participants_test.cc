// A secured drone flying PX4 (dds::DroneParticipants, `agent --vehicle px4 --security DIR`): the
// swarm's topics on a secured participant in the swarm's domain, the PX4 link on a participant
// without security (PX4's uXRCE-DDS bridge has none) in PX4's domain (dds::defaultPx4Domain).
// This test process is drone 0. Two child processes (this binary running the disabled Px4Child
// test): one plays PX4's bridge (odometry out, setpoints in, no security, PX4's domain) and a
// secured drone 1, the other an intruder without credentials publishing swarm trajectories as
// drone 1 in the swarm's domain. The link and the bridge hear each other, so do the two drones;
// the intruder is never heard by drone 0.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli_test_util.h"
#include "dds_test_util.h"
#include "idl/px4_msgs.h"
#include "swarmplan/common/check.h"
#include "swarmplan/dds/clock.h"
#include "swarmplan/dds/dds_error.h"
#include "swarmplan/dds/dds_transport.h"
#include "swarmplan/dds/px4_link.h"
#include "swarmplan/dds/security_credentials.h"

extern char** environ;

namespace swarmplan::dds {
namespace {

using swarmplan::testing::loopbackConfigUri;
using swarmplan::testing::sampleMsg;
using swarmplan::testing::useLoopbackDomain;
using swarmplan::testing::waitFor;
using Kind = traj::TrajectoryMsg::Kind;

constexpr std::uint64_t kIntruderSeq = 5000000;  // the intruder's messages start here
constexpr const char* kCredentialsEnv = "SWARMPLAN_TEST_CREDENTIALS";
constexpr const char* kRoleEnv = "SWARMPLAN_TEST_PX4_ROLE";

Qos px4Qos() { return Qos().bestEffort().keepLast(8).volatileDurability(); }

/// A child: "bridge" (PX4's bridge and drone 1) or "intruder", until drone 0 says done (or 20 s
/// pass). The bridge fails unless it got setpoints and drone 1 heard drone 0.
TEST(Px4Child, DISABLED_BridgeOrIntruder) {
  const char* creds = std::getenv(kCredentialsEnv);
  const char* role = std::getenv(kRoleEnv);
  if (std::getenv("SWARMPLAN_DDS_TEST_DOMAIN") == nullptr || creds == nullptr || role == nullptr) {
    GTEST_SKIP() << "run by Px4Participants";
  }
  const int domain = useLoopbackDomain();
  const bool bridge = std::string(role) == "bridge";
  // The bridge side: drone 1 as a drone flying PX4 is, its participant for PX4 in PX4's domain.
  const DroneParticipants parts(
      bridge ? ParticipantOptions{domain, loopbackConfigUri(), {creds, "drone_1"}}
             : ParticipantOptions{domain, loopbackConfigUri(), {}},
      bridge ? std::optional<int>(defaultPx4Domain(domain, true)) : std::nullopt);
  const Topic odometry(parts.px4(), px4_msgs_msg_dds__VehicleOdometry__desc,
                       "rt/fmu/out/vehicle_odometry", px4Qos());
  Writer odometry_writer(parts.px4(), odometry, px4Qos());
  const Topic setpoint(parts.px4(), px4_msgs_msg_dds__TrajectorySetpoint__desc,
                       "rt/fmu/in/trajectory_setpoint", px4Qos());
  Reader setpoint_reader(parts.px4(), setpoint, px4Qos());
  DdsTransport drone1(parts.swarm(), DdsTransportOptions{.agent_id = 1});
  std::size_t setpoints = 0, from_drone0 = 0;
  const double deadline = steadyClockS() + 20.0;
  for (std::uint64_t k = 1; steadyClockS() < deadline; ++k) {
    const double now = steadyClockS();
    if (bridge) {
      px4_msgs_msg_dds__VehicleOdometry_ odo{};
      odo.timestamp = k;
      odometry_writer.write(&odo);
    }
    drone1.publish(now, sampleMsg(1, bridge ? k : kIntruderSeq + k, Kind::kCommitted, now));
    setpoints += setpoint_reader.takeEach<px4_msgs_msg_dds__TrajectorySetpoint_>(
        [](const px4_msgs_msg_dds__TrajectorySetpoint_&, const dds_sample_info_t&) {});
    for (const auto& m : drone1.poll(now)) from_drone0 += m.agent_id == 0 ? 1 : 0;
    for (const DroneStateMsg& s : drone1.pollStates(now)) {
      if (s.agent_id == 0 && s.status == DroneStateMsg::Status::kDone) {
        if (bridge) {
          EXPECT_GT(setpoints, 0u) << "the bridge got no setpoint";
          EXPECT_GT(from_drone0, 0u) << "drone 1 did not hear drone 0";
        }
        return;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (bridge) FAIL() << "no done from drone 0";
}

pid_t spawnChild(const char* role) {
  setenv(kRoleEnv, role, 1);
  std::string exe = "/proc/self/exe";
  std::string filter = "--gtest_filter=Px4Child.DISABLED_BridgeOrIntruder";
  std::string disabled = "--gtest_also_run_disabled_tests";
  std::vector<char*> argv = {exe.data(), filter.data(), disabled.data(), nullptr};
  pid_t child = -1;
  EXPECT_EQ(posix_spawn(&child, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  return child;
}

TEST(Px4Participants, Px4LinkIsUnsecuredInItsOwnDomainBesideASecuredSwarm) {
  const int domain = useLoopbackDomain();
  const std::string creds = testing::tempDir(fmt::format("px4_participants_{}", getpid()));
  writeSwarmCredentials(creds, {"drone_0", "drone_1"});
  setenv("SWARMPLAN_DDS_TEST_DOMAIN", std::to_string(domain).c_str(), 1);
  setenv(kCredentialsEnv, creds.c_str(), 1);
  const int px4_domain = defaultPx4Domain(domain, true);
  EXPECT_NE(px4_domain, domain);
  const DroneParticipants parts(ParticipantOptions{domain, loopbackConfigUri(), {creds, "drone_0"}},
                                px4_domain);
  ASSERT_TRUE(parts.separate());
  EXPECT_TRUE(parts.swarm().security().enabled());
  EXPECT_FALSE(parts.px4().security().enabled());
  EXPECT_EQ(parts.px4().domainId(), px4_domain);
  Px4Link link(parts.px4(), 0);
  DdsTransport swarm(parts.swarm(), DdsTransportOptions{.agent_id = 0});
  const pid_t children[2] = {spawnChild("bridge"), spawnChild("intruder")};

  std::size_t odometry = 0, from_drone1 = 0, from_intruder = 0;
  double heard_at = -1.0;  // then 2 s more: time for an intruder's message to get through
  const double deadline = steadyClockS() + 15.0;
  for (std::uint64_t k = 1; steadyClockS() < deadline; ++k) {
    const double now = steadyClockS();
    link.sendSetpoint(runtime::Px4Setpoint{});
    swarm.publish(now, sampleMsg(0, k, Kind::kCommitted, now));
    odometry += link.poll(now).odometry.size();
    for (const auto& m : swarm.poll(now)) {
      if (m.seq >= kIntruderSeq) {
        ++from_intruder;
      } else if (m.agent_id == 1) {
        ++from_drone1;
      }
    }
    swarm.pollStates(now);
    if (heard_at < 0.0 && odometry > 0 && from_drone1 > 0) heard_at = now;
    if (heard_at >= 0.0 && now > heard_at + 2.0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // Stop the children: the bridge by drone 0's done, the unheard intruder by SIGTERM.
  int status[2] = {-1, -1};
  kill(children[1], SIGTERM);
  const bool ended = waitFor(
      [&] {
        DroneStateMsg done;
        done.agent_id = 0;
        done.stamp_s = steadyClockS();
        done.status = DroneStateMsg::Status::kDone;
        swarm.publishState(steadyClockS(), done);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        return waitpid(children[0], &status[0], WNOHANG) == children[0];
      },
      25.0);
  for (int i = 0; i < 2; ++i) {
    if (i == 0 && ended) continue;
    kill(children[i], SIGKILL);
    waitpid(children[i], &status[i], 0);
  }
  EXPECT_GT(odometry, 0u) << "the PX4 link heard no odometry from the (unsecured) bridge";
  EXPECT_GT(from_drone1, 0u) << "drone 0 did not hear the secured drone 1";
  EXPECT_EQ(from_intruder, 0u) << "an unsecured participant was heard on the swarm's topics";
  ASSERT_TRUE(ended) << "the bridge did not end";
  EXPECT_TRUE(WIFEXITED(status[0]) && WEXITSTATUS(status[0]) == 0) << "bridge status " << status[0];
}

TEST(Px4Participants, Px4OnTheSecuredSwarmsDomainIsRefused) {
  const int domain = useLoopbackDomain();
  const std::string creds = testing::tempDir(fmt::format("px4_same_domain_{}", getpid()));
  writeSwarmCredentials(creds, {"drone_0"});
  try {
    const DroneParticipants parts(ParticipantOptions{domain, "", {creds, "drone_0"}}, domain);
    FAIL() << "accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("put PX4 on another domain"), std::string::npos)
        << e.what();
  }
}

TEST(Px4Participants, OneParticipantWithoutSecurityOrWithoutPx4) {
  const int domain = useLoopbackDomain();
  const DroneParticipants insecure(ParticipantOptions{domain, "", {}},
                                   defaultPx4Domain(domain, false));
  EXPECT_FALSE(insecure.separate());
  EXPECT_EQ(&insecure.px4(), &insecure.swarm());
  const DroneParticipants no_px4(ParticipantOptions{domain, "", {}}, std::nullopt);
  EXPECT_FALSE(no_px4.separate());
  EXPECT_EQ(defaultPx4Domain(7, false), 7);
  EXPECT_EQ(defaultPx4Domain(7, true), 8);
  EXPECT_EQ(defaultPx4Domain(230, true), 229);
}

TEST(Px4Participants, CycloneRefusesAnUnsecuredParticipantAfterASecuredOne) {
  // Why a secured drone's PX4 link needs a domain of its own (Cyclone DDS 0.10.2): once a
  // secured participant exists in a domain, a participant without security properties is
  // refused ("validate_local_identity: missing property 'dds.sec.auth.identity_certificate'").
  // (One made before it is created, but creating a topic on it then crashes in
  // dds_create_topic.)
  const int domain = useLoopbackDomain();
  const std::string creds = testing::tempDir(fmt::format("px4_order_{}", getpid()));
  writeSwarmCredentials(creds, {"drone_0"});
  const Participant secured(ParticipantOptions{domain, "", {creds, "drone_0"}});
  EXPECT_THROW(Participant(ParticipantOptions{domain, "", {}}), DdsError);
}

}  // namespace
}  // namespace swarmplan::dds
