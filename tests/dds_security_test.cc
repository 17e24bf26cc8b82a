// DDS Security (dds/security.h): `swarmplan security init` writes signed credentials, and a
// secured `swarmplan launch` of launch3 flies unchanged next to an intruder (a participant
// without credentials publishing fake trajectories as drone 1: never matched) and an insider
// (drone 2's credentials publishing as drone 1: delivered, rejected and counted).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli_test_util.h"
#include "dds_test_util.h"
#include "swarmplan/dds/dds_error.h"
#include "swarmplan/dds/dds_transport.h"
#include "swarmplan/dds/security.h"
#include "swarmplan/dds/security_credentials.h"
#include "swarmplan/dds/swarm_topics.h"
#include "swarmplan/dds/writer.h"
#include "test_scale.h"

namespace swarmplan::testing {
namespace {

namespace fs = std::filesystem;
using Kind = traj::TrajectoryMsg::Kind;

constexpr std::uint64_t kFakeSeq = 7000000;  // the attackers' messages start here

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Credentials for launch3 (drone_0..2 and recorder), made once per test process.
const std::string& credentials() {
  static const std::string dir = [] {
    const std::string d = tempDir(fmt::format("security_{}", getpid()));
    const CliResult r = runCli(fmt::format("security init {} --scenario {} --quiet", d,
                                           sourcePath("configs/scenarios/launch3.yaml")));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return d;
  }();
  return dir;
}

std::string securedLaunchArgs(const std::string& out, int domain) {
  return fmt::format(
      "launch {} --out {} --domain {} --dds-config {} --timeout-s {} --plan-budget-ms {} "
      "--linger-s 0.5 --quiet --security {}",
      sourcePath("configs/scenarios/launch3.yaml"), out, domain,
      sourcePath("configs/dds/loopback.xml"), scaled(40, 90), scaled(100, 400), credentials());
}

/// A committed "drone 1" trajectory parked at the crossing's centre for 15 s.
traj::TrajectoryMsg fakeMsg(std::uint64_t seq, double now) {
  traj::TrajectoryMsg m = sampleMsg(1, seq, Kind::kCommitted, now);
  for (auto& p : m.control_points) p = Vec3(0.0, 0.0, 1.0);
  return m;
}

/// Runs the secured launch on its own thread while `attacker` publishes fakes as drone 1 every
/// 50 ms; returns the launch's result and the most readers the attacker's writer matched.
CliResult launchUnderAttack(const std::string& out, int domain, dds::DdsTransport& attacker,
                            std::size_t* max_matched) {
  std::atomic<bool> done{false};
  CliResult r;
  std::thread launch([&] {
    r = runCli(securedLaunchArgs(out, domain));
    done = true;
  });
  std::uint64_t seq = kFakeSeq;
  *max_matched = 0;
  while (!done) {
    const double now = dds::wallClockS();
    attacker.publish(now, fakeMsg(seq++, now));
    dds::DroneStateMsg st;
    st.agent_id = 1;
    st.stamp_s = now;
    st.position_m = Vec3(0.0, 0.0, 1.0);
    st.status = dds::DroneStateMsg::Status::kFlying;
    attacker.publishState(now, st);
    attacker.poll(now);
    attacker.pollStates(now);
    *max_matched = std::max(*max_matched, attacker.matchedReaders());
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  launch.join();
  return r;
}

/// The flight is what it is without attackers, and no fake reached the recording.
void expectUnchangedFlight(const CliResult& r, const std::string& out) {
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(readText(out + "/summary.json"));
  EXPECT_TRUE(j["collision_free"].get<bool>()) << j.dump(2);
  EXPECT_TRUE(j["obstacle_collision_free"].get<bool>());
  EXPECT_TRUE(j["all_reached_goal"].get<bool>()) << j.dump(2);
  for (const auto& a : j["agents"]) EXPECT_EQ(a["exit_reason"], "reached_goal");
  const std::string trajs = readText(out + "/trajectories.jsonl");
  EXPECT_FALSE(trajs.empty());
  EXPECT_EQ(trajs.find(fmt::format("\"seq\":{}", kFakeSeq)), std::string::npos);
}

int senderRejections(const std::string& out) {
  const nlohmann::json j = nlohmann::json::parse(readText(out + "/summary.json"));
  int n = 0;
  for (const auto& a : j["agents"]) {
    EXPECT_TRUE(a["messages_rejected_sender_identity"].is_number()) << a.dump();
    if (a["messages_rejected_sender_identity"].is_number()) {
      n += a["messages_rejected_sender_identity"].get<int>();
    }
  }
  return n;
}

TEST(DdsSecurity, PartitionNames) {
  EXPECT_EQ(dds::droneIdentity(7), "drone_7");
  EXPECT_EQ(dds::droneIdFromPartition("drone_0"), 0);
  EXPECT_EQ(dds::droneIdFromPartition("drone_42"), 42);
  for (const char* bad : {"drone_", "drone_x", "drone_1x", "drone_01", "drone_*", "recorder", "",
                          "drone_-1", "drone_9999999999"}) {
    EXPECT_FALSE(dds::droneIdFromPartition(bad).has_value()) << bad;
  }
}

TEST(DdsSecurity, InitWritesSignedCredentials) {
  const std::string& d = credentials();
  for (const char* f : {"ca.pem", "ca_key.pem", "governance.xml", "governance.p7s"}) {
    EXPECT_TRUE(fs::is_regular_file(d + "/" + f)) << f;
  }
  for (const char* name : {"drone_0", "drone_1", "drone_2", "recorder"}) {
    for (const char* f : {"cert.pem", "key.pem", "permissions.xml", "permissions.p7s"}) {
      EXPECT_TRUE(fs::is_regular_file(fmt::format("{}/{}/{}", d, name, f))) << name << f;
    }
    EXPECT_EQ(fs::status(fmt::format("{}/{}/key.pem", d, name)).permissions() & fs::perms::all,
              fs::perms::owner_read | fs::perms::owner_write);
    const std::string perms = readText(fmt::format("{}/{}/permissions.p7s", d, name));
    EXPECT_NE(perms.find("application/x-pkcs7-signature"), std::string::npos) << name;
    EXPECT_NE(perms.find(fmt::format("<partition>{}</partition>", name)), std::string::npos);
    // The signature verifies against the swarm CA.
    const CliResult v = [&] {
      CliResult out;
      const std::string cmd = fmt::format(
          "openssl smime -verify -in {}/{}/permissions.p7s -CAfile {}/ca.pem -out /dev/null 2>&1",
          d, name, d);
      out.exit_code = WEXITSTATUS(std::system(cmd.c_str()));
      return out;
    }();
    EXPECT_EQ(v.exit_code, 0) << name;
  }
  const std::string gov = readText(d + "/governance.xml");
  for (const char* rule :
       {"<allow_unauthenticated_participants>false</allow_unauthenticated_participants>",
        "<enable_join_access_control>true</enable_join_access_control>",
        "<data_protection_kind>ENCRYPT</data_protection_kind>"}) {
    EXPECT_NE(gov.find(rule), std::string::npos) << rule;
  }
  const CliResult missing = runCli(fmt::format("agent {} --id 0 --security {}/nowhere --quiet",
                                               sourcePath("configs/scenarios/launch3.yaml"), d));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("swarmplan security init"), std::string::npos) << missing.output;
}

TEST(DdsSecurity, IntruderWithoutCredentialsIsNotHeard) {
  const int domain = useLoopbackDomain();
  const std::string out = tempDir("security_intruder");
  dds::Participant intruder(dds::ParticipantOptions{.domain_id = domain});
  dds::DdsTransport t(intruder, dds::DdsTransportOptions{.agent_id = 1});
  std::size_t max_matched = 0;
  const CliResult r = launchUnderAttack(out, domain, t, &max_matched);
  expectUnchangedFlight(r, out);
  EXPECT_EQ(max_matched, 0u) << "a secured participant matched the intruder";
  EXPECT_EQ(t.counters().received, 0u) << "the intruder heard the swarm";
  EXPECT_EQ(senderRejections(out), 0);
}

TEST(DdsSecurity, InsiderCannotPublishAsAnotherDrone) {
  const int domain = useLoopbackDomain();
  const std::string out = tempDir("security_insider");
  dds::ParticipantOptions popt{.domain_id = domain};
  popt.security = {credentials(), dds::droneIdentity(2)};
  dds::Participant insider(popt);
  {  // Its permissions refuse a writer on drone 1's partition.
    const dds::Topic topic(insider, swarmplan_msgs_msg_dds__Trajectory__desc, dds::kTrajectoryTopic,
                           dds::trajectoryQos());
    EXPECT_THROW(dds::Writer(insider, topic, dds::Qos(dds::trajectoryQos()).partition("drone_1")),
                 dds::DdsError);
  }
  // On its own partition it is delivered, claiming agent 1: every receiver rejects it.
  dds::DdsTransport t(insider, dds::DdsTransportOptions{.agent_id = 1});
  std::size_t max_matched = 0;
  const CliResult r = launchUnderAttack(out, domain, t, &max_matched);
  expectUnchangedFlight(r, out);
  EXPECT_GT(max_matched, 0u) << "the insider was never matched: the test proves nothing";
  EXPECT_GT(senderRejections(out), 0) << readText(out + "/agents/agent_0.json");
}

/// launch3 with a blocked goal ending a flight after `blocked_after_s` (agent section).
std::string launch3Blocking(double blocked_after_s) {
  const std::string path = tempDir(fmt::format("launch3_blocking_{}", getpid())) + "/launch3.yaml";
  std::ofstream(path) << readText(sourcePath("configs/scenarios/launch3.yaml"))
                      << fmt::format("agent:\n  blocked_after_s: {}\n", blocked_after_s);
  return path;
}

/// A secured launch of `scenario` while an insider with drone 2's own credentials publishes as
/// drone 2 (beside the real one) a committed trajectory parked at `at`, and states there, every
/// 50 ms; its seq counts from 1, as a restarted drone's would.
CliResult launchWithParkedInsider(const std::string& scenario, const std::string& out, int domain,
                                  const Vec3& at) {
  dds::ParticipantOptions popt{.domain_id = domain};
  popt.security = {credentials(), dds::droneIdentity(2)};
  dds::Participant insider(popt);
  dds::DdsTransport t(insider, dds::DdsTransportOptions{.agent_id = 2});
  std::atomic<bool> done{false};
  CliResult r;
  std::thread launch([&] {
    r = runCli(fmt::format(
        "launch {} --out {} --domain {} --dds-config {} --timeout-s {} --plan-budget-ms {} "
        "--linger-s 0.5 --quiet --security {}",
        scenario, out, domain, sourcePath("configs/dds/loopback.xml"), scaled(40, 90),
        scaled(100, 400), credentials()));
    done = true;
  });
  // The swarm's time base: wall clock minus the launch's epoch (launch.json, written first), so
  // that the fakes are stamped as the drones stamp theirs.
  double epoch_s = -1.0;
  while (!done && epoch_s < 0.0) {
    std::ifstream in(out + "/launch.json");
    if (in.good()) {
      const nlohmann::json lj = nlohmann::json::parse(in, nullptr, false);
      if (lj.is_object() && lj.contains("epoch_s")) epoch_s = lj["epoch_s"].get<double>();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::uint64_t seq = 1;
  while (!done) {
    const double now = dds::wallClockS() - epoch_s;
    traj::TrajectoryMsg m = sampleMsg(2, seq++, Kind::kCommitted, now);
    for (auto& p : m.control_points) p = at;
    t.publish(now, m);
    dds::DroneStateMsg st;
    st.agent_id = 2;
    st.stamp_s = now;
    st.position_m = at;
    st.status = dds::DroneStateMsg::Status::kFlying;
    t.publishState(now, st);
    (void)t.poll(now);
    (void)t.pollStates(now);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  launch.join();
  return r;
}

bool flaggedAs(const nlohmann::json& agent, int id, const std::string& reason) {
  for (const auto& f : agent["flagged_peers"]) {
    if (f["id"] == id && f["reason"] == reason) return true;
  }
  return false;
}

TEST(DdsSecurity, AnInsiderParkedOnAGoalIsFlaggedAndTheDroneItBlocksSaysSo) {
  // Issue 33's attack: drone 2's credentials, a stop parked on drone 0's goal. Drone 0 flags
  // drone 2 (two participants take turns at its id), still avoids what it claims, and ends its
  // flight as blocked after 6 s instead of timing out silently; the launch exits 1.
  const int domain = useLoopbackDomain();
  const std::string out = tempDir("security_parked_on_goal");
  const CliResult r =
      launchWithParkedInsider(launch3Blocking(6.0), out, domain, Vec3(4.0, 2.0, 1.0));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("drone 0 did not reach its goal: blocked"), std::string::npos)
      << r.output;
  const nlohmann::json a0 = nlohmann::json::parse(readText(out + "/agents/agent_0.json"));
  EXPECT_EQ(a0["exit_code"], 4) << a0.dump(2);
  EXPECT_EQ(a0["exit_reason"], "blocked");
  EXPECT_NE(a0["exit_detail"].get<std::string>().find("goal blocked by drone 2 for"),
            std::string::npos)
      << a0["exit_detail"];
  EXPECT_FALSE(a0["reached_goal"].get<bool>());
  EXPECT_TRUE(flaggedAs(a0, 2, "two_writers")) << a0["flagged_peers"].dump();
  EXPECT_GE(a0["transport"]["contested_ids"].get<int>(), 1);
  EXPECT_EQ(a0["goal_blocked"]["by"], 2) << a0.dump(2);
  // The recording is the real drones': the launcher pinned drone 2 to its own agent's
  // participant, so the insider's states at drone 0's goal are dropped, not a collision.
  const nlohmann::json j = nlohmann::json::parse(readText(out + "/summary.json"));
  EXPECT_TRUE(j["collision_free"].get<bool>()) << j.dump(2);
  EXPECT_GT(j["recorder"].value("impostor_samples", std::uint64_t{0}), 0u) << j["recorder"].dump();
  EXPECT_FALSE(j["all_reached_goal"].get<bool>());
}

TEST(DdsSecurity, AnInsiderParkedOffEveryWayIsFlaggedAndBlocksNobody) {
  // The same insider parked in a corner no drone flies through: flagged, and every drone home.
  const int domain = useLoopbackDomain();
  const std::string out = tempDir("security_parked_aside");
  const CliResult r =
      launchWithParkedInsider(launch3Blocking(6.0), out, domain, Vec3(-5.5, -3.5, 1.5));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(readText(out + "/summary.json"));
  EXPECT_TRUE(j["all_reached_goal"].get<bool>()) << j.dump(2);
  EXPECT_TRUE(j["collision_free"].get<bool>());
  const nlohmann::json a0 = nlohmann::json::parse(readText(out + "/agents/agent_0.json"));
  EXPECT_TRUE(flaggedAs(a0, 2, "two_writers")) << a0["flagged_peers"].dump();
  EXPECT_TRUE(a0["goal_blocked"].is_null()) << a0.dump(2);
}

TEST(DdsSecurity, DroneThatCannotStartFailsTheLaunch) {
  // Drone 0's key is garbage (its files exist, so the launch starts): its agent exits 1 at
  // start, the others fly. That drone died, is not at its goal, and the launch exits 1.
  const std::string creds = tempDir(fmt::format("security_broken_{}", getpid()));
  fs::copy(credentials(), creds, fs::copy_options::recursive);
  std::ofstream(creds + "/drone_0/key.pem", std::ios::trunc) << "not a key\n";
  const std::string out = tempDir("security_broken_launch");
  const int domain = useLoopbackDomain();
  const CliResult r = runCli(fmt::format(
      "launch {} --out {} --domain {} --dds-config {} --timeout-s {} --plan-budget-ms {} "
      "--linger-s 0.5 --quiet --security {}",
      sourcePath("configs/scenarios/launch3.yaml"), out, domain,
      sourcePath("configs/dds/loopback.xml"), scaled(40, 90), scaled(100, 400), creds));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("drone 0 did not reach its goal: error (exit 1)"), std::string::npos)
      << r.output;
  const nlohmann::json j = nlohmann::json::parse(readText(out + "/summary.json"));
  EXPECT_EQ(j["agents_died"], nlohmann::json::array({0})) << j.dump(2);
  EXPECT_FALSE(j["agents"][0]["reached_goal"].get<bool>());
  EXPECT_EQ(j["agents"][0]["outcome"], "error (exit 1)");
  EXPECT_FALSE(j["all_reached_goal"].get<bool>());
  EXPECT_FALSE(j["all_agents_succeeded"].get<bool>());
}

}  // namespace
}  // namespace swarmplan::testing
