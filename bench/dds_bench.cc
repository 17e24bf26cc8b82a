// DDS round trip of one trajectory message (100 control points) between two processes over
// loopback (configs/dds/loopback.xml): this process publishes as agent 1, a forked child echoes
// it back as agent 2; the time from publish to receiving the echo is one round trip (two DDS
// deliveries, each including the receiver's wait-set wake-up). Reports p50/p99 in microseconds.
// BM_DdsRoundTripTwoProcessesSecured: the same with DDS Security (dds/security.h; credentials
// made in a temporary directory first): authenticated, data and metadata encrypted, senders
// checked against their identity's partition.
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "swarmplan/common/stats.h"
#include "swarmplan/dds/clock.h"
#include "swarmplan/dds/dds_transport.h"
#include "swarmplan/dds/security.h"
#include "swarmplan/dds/security_credentials.h"

namespace {

using swarmplan::dds::DdsTransport;
using swarmplan::dds::DdsTransportOptions;
using swarmplan::dds::Participant;
using swarmplan::dds::ParticipantOptions;
using swarmplan::dds::steadyClockS;

constexpr int kPoints = 100;

swarmplan::traj::TrajectoryMsg benchMsg(std::uint64_t seq) {
  swarmplan::traj::TrajectoryMsg m;
  m.agent_id = 1;
  m.seq = seq;
  m.dt_s = 0.15;
  m.stamp_s = steadyClockS();
  for (int i = 0; i < kPoints; ++i) m.control_points.emplace_back(0.1 * i, 0.2 * i, 1.0);
  return m;
}

bool waitMatched(const DdsTransport& t, double timeout_s) {
  const double deadline = steadyClockS() + timeout_s;
  while (t.matchedReaders() < 1 || t.matchedWriters() < 1) {
    if (steadyClockS() > deadline) return false;
    usleep(1000);
  }
  return true;
}

/// Agent `id`'s participant, secured as drone_<id> when sec_dir is not empty.
ParticipantOptions participantOptions(int domain, const std::string& sec_dir, int id) {
  ParticipantOptions o{.domain_id = domain};
  if (!sec_dir.empty()) o.security = {sec_dir, swarmplan::dds::droneIdentity(id)};
  return o;
}

[[noreturn]] void echoPeer(int domain, const std::string& sec_dir) {
  Participant participant(participantOptions(domain, sec_dir, 2));
  DdsTransport t(participant, DdsTransportOptions{.agent_id = 2, .subscribe_states = false});
  const double deadline = steadyClockS() + 120.0;  // the parent kills us long before
  while (steadyClockS() < deadline) {
    t.waitForData(0.1);
    for (auto m : t.poll(steadyClockS())) {
      m.agent_id = 2;
      t.publish(steadyClockS(), m);
    }
  }
  _exit(0);
}

void roundTrip(benchmark::State& state, const std::string& sec_dir) {
  setenv("CYCLONEDDS_URI", "file://" SWARMPLAN_DDS_LOOPBACK_XML, 1);
  const int domain = 1 + static_cast<int>((getpid() + (sec_dir.empty() ? 0 : 1)) % 229);
  // Fork before this process creates any DDS entity: the child starts Cyclone afresh.
  const pid_t child = fork();
  if (child == 0) echoPeer(domain, sec_dir);
  {
    Participant participant(participantOptions(domain, sec_dir, 1));
    DdsTransport t(participant, DdsTransportOptions{.agent_id = 1, .subscribe_states = false});
    std::vector<double> rtt_us;
    if (!waitMatched(t, 10.0)) {
      state.SkipWithError("echo peer not discovered");
    } else {
      std::uint64_t seq = 0;
      auto roundTrip = [&]() -> double {
        const auto msg = benchMsg(++seq);
        t.publish(msg.stamp_s, msg);
        for (;;) {
          if (!t.waitForData(2.0)) return -1.0;
          for (const auto& m : t.poll(steadyClockS())) {
            if (m.seq == seq) return steadyClockS() - msg.stamp_s;
          }
        }
      };
      for (int i = 0; i < 100; ++i) roundTrip();  // warm up
      for (auto _ : state) {
        const double rtt = roundTrip();
        if (rtt < 0.0) {
          state.SkipWithError("echo lost");
          break;
        }
        state.SetIterationTime(rtt);
        rtt_us.push_back(1e6 * rtt);
      }
      state.counters["p50_us"] = swarmplan::quantile(rtt_us, 0.5);
      state.counters["p99_us"] = swarmplan::quantile(rtt_us, 0.99);
      state.counters["max_us"] = swarmplan::quantile(rtt_us, 1.0);
      state.counters["rejected"] = static_cast<double>(t.counters().rejected());
    }
  }
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
}
void BM_DdsRoundTripTwoProcesses(benchmark::State& state) { roundTrip(state, {}); }
BENCHMARK(BM_DdsRoundTripTwoProcesses)
    ->Iterations(5000)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

void BM_DdsRoundTripTwoProcessesSecured(benchmark::State& state) {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("swarmplan_bench_security_" + std::to_string(getpid())))
                              .string();
  swarmplan::dds::writeSwarmCredentials(dir, {"drone_1", "drone_2"});
  roundTrip(state, dir);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_DdsRoundTripTwoProcessesSecured)
    ->Iterations(5000)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
