#include "swarmplan/dds/drone_runtime.h"

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <thread>

#include "swarmplan/common/check.h"
#include "swarmplan/common/stats.h"
#include "swarmplan/dds/clock.h"
#include "swarmplan/dds/dds_transport.h"
#include "swarmplan/dds/swarm_topics.h"
#include "swarmplan/run/scenario_run.h"
#include "swarmplan/runtime/peer_liveness.h"
#include "swarmplan/runtime/stop_signal.h"
#include "swarmplan/runtime/tracked_vehicle.h"

namespace swarmplan::dds {
namespace {

using Status = DroneStateMsg::Status;

/// The control thread's own writer of rt/swarmplan/state (DdsTransport is single-threaded).
class StateWriter {
 public:
  explicit StateWriter(const Participant& p)
      : topic_(p, swarmplan_msgs_msg_dds__DroneState__desc, kStateTopic, stateQos()),
        writer_(p, topic_, stateQos()) {}
  bool write(const DroneStateMsg& m) {
    DroneStateSample sample{};
    encode(m, &sample);
    return writer_.write(&sample) == DDS_RETCODE_OK;
  }

 private:
  Topic topic_;
  Writer writer_;
};

double cpuSecondsSelf() {
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
}

void sleepS(double s) {
  if (s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(s));
}

/// What the planning thread hands to the control thread.
struct Shared {
  std::mutex mutex;
  std::shared_ptr<const traj::UniformBspline> reference;  // guarded by mutex
  std::atomic<bool> quit{false};
  std::atomic<bool> agent_done{false};      // committed trajectory ends at the goal
  std::atomic<bool> failed{false};          // set when the drone gives up (timeout, signal)
  std::atomic<double> at_goal_since{-1.0};  // runtime time the vehicle came to rest at the goal
  std::atomic<std::uint64_t> states_published{0};
  std::atomic<std::uint64_t> state_write_failures{0};
};

struct ControlResult {
  double jerk_integral = 0.0;
  double max_tracking_error = 0.0;
  double max_lag_s = 0.0;
  Vec3 final_position = Vec3::Zero();
};

}  // namespace

nlohmann::json runDrone(const config::Scenario& s, const DroneRuntimeOptions& o) {
  SP_CHECK(o.id >= 0 && o.id < static_cast<int>(s.agents.size()),
           "agent id {} not in [0, {}] of scenario {}", o.id, s.agents.size() - 1, s.name);
  SP_CHECK(o.state_rate_hz >= 20.0 && o.state_rate_hz <= s.simulation.control_rate_hz,
           "state rate {} Hz must be in [20, control rate {}]", o.state_rate_hz,
           s.simulation.control_rate_hz);
  const auto clock = [&o] { return wallClockS() - o.epoch_s; };
  const double wall_start = clock();
  const double cpu_start = cpuSecondsSelf();
  const auto& spec = s.agents[static_cast<std::size_t>(o.id)];
  const int n = static_cast<int>(s.agents.size());
  auto log = [&](const std::string& line) {
    if (o.verbose) fmt::print(stderr, "[agent {} t={:.2f}] {}\n", o.id, clock(), line);
  };

  const run::WorldMaps maps =
      run::buildMaps(s.world, s.vehicle.radius_m + s.planner.safety_margin_m);
  planner::Planner planner(run::plannerOptions(s), maps.inflated.get(), maps.esdf.get(),
                           [] { return steadyClockS(); });
  planner.setCheckField(maps.exact.get());
  swarm::AgentOptions aopt = run::agentOptions(s, o.id);
  aopt.plan_budget_s = o.plan_budget_s;

  Participant participant(o.participant);
  DdsTransportOptions topt;
  topt.agent_id = o.id;
  // Delay injection from the scenario's network section: fixed delay + uniform jitter bounded
  // like the simulator's (a normal jitter's bound is 3 sigma, run::maxNetworkDelayS).
  topt.delay.fixed_s = s.network.delay_ms * 1e-3;
  topt.delay.jitter_s = std::max(0.0, run::maxNetworkDelayS(s.network) - topt.delay.fixed_s);
  topt.delay.seed = (s.network.seed * 0x9E3779B97F4A7C15ULL) ^ static_cast<std::uint64_t>(o.id);
  DdsTransport transport(participant, topt);
  StateWriter state_writer(participant);
  if (s.network.loss_probability > 0.0) {
    log(fmt::format("network.loss_probability {} is not injected by the DDS runtime",
                    s.network.loss_probability));
  }

  Shared shared;
  shared.reference = std::make_shared<const traj::UniformBspline>(std::vector<Vec3>(4, spec.start),
                                                                  wall_start, aopt.knot_span_s);
  ControlResult control;
  sim::VehicleParams vp;
  vp.mass_kg = s.vehicle.mass_kg;
  vp.inertia_kgm2 = s.vehicle.inertia_kgm2;
  const double goal_tol = s.simulation.goal_tolerance_m;

  std::thread control_thread([&] {
    runtime::TrackedVehicle vehicle(vp, {}, spec.start, wall_start, s.simulation.control_rate_hz);
    const double h = vehicle.vehicle().periodS();
    const double state_period = 1.0 / o.state_rate_hz;
    double next_state_s = wall_start;
    while (!shared.quit.load()) {
      std::shared_ptr<const traj::UniformBspline> ref;
      {
        std::lock_guard<std::mutex> lock(shared.mutex);
        ref = shared.reference;
      }
      vehicle.advanceTo(clock(), *ref);
      const bool at_goal = (vehicle.position() - spec.goal).norm() <= goal_tol &&
                           vehicle.velocity().norm() < o.at_rest_speed_mps &&
                           shared.agent_done.load();
      if (!at_goal) {
        shared.at_goal_since.store(-1.0);
      } else if (shared.at_goal_since.load() < 0.0) {
        shared.at_goal_since.store(vehicle.time());
      }
      if (vehicle.time() >= next_state_s - 1e-9) {
        DroneStateMsg m;
        m.agent_id = o.id;
        m.stamp_s = vehicle.time();
        m.position_m = vehicle.position();
        m.velocity_mps = vehicle.velocity();
        m.status = at_goal ? Status::kDone : Status::kFlying;
        if (state_writer.write(m)) {
          shared.states_published.fetch_add(1);
        } else {
          shared.state_write_failures.fetch_add(1);
        }
        next_state_s = std::max(next_state_s + state_period, vehicle.time() - state_period);
      }
      sleepS(std::min(h, vehicle.time() + h - clock()));
    }
    DroneStateMsg last;
    last.agent_id = o.id;
    last.stamp_s = vehicle.time();
    last.position_m = vehicle.position();
    last.velocity_mps = vehicle.velocity();
    last.status = shared.failed.load() ? Status::kStopped : Status::kDone;
    if (state_writer.write(last)) shared.states_published.fetch_add(1);
    control.jerk_integral = vehicle.jerkIntegral();
    control.max_tracking_error = vehicle.maxTrackingError();
    control.max_lag_s = vehicle.maxLagS();
    control.final_position = vehicle.position();
  });

  // Stops and joins the control thread on every way out of this function (also exceptions).
  struct JoinControl {
    Shared& shared;
    std::thread& thread;
    ~JoinControl() {
      shared.quit.store(true);
      if (thread.joinable()) thread.join();
    }
  } join_control{shared, control_thread};

  runtime::PeerLiveness liveness(o.peer_timeout_s);
  auto pollPeers = [&](double now) {
    for (const DroneStateMsg& st : transport.pollStates(now)) {
      if (st.agent_id >= n) continue;  // not a drone of this scenario (a tool)
      liveness.onState(st.agent_id, now, st.status == Status::kDone);
    }
    for (int lost : liveness.update(now)) {
      log(
          fmt::format("peer {} lost: no state for {:.1f} s; keeping its last committed trajectory "
                      "as an obstacle",
                      lost, o.peer_timeout_s));
    }
  };

  // Start-up: wait (bounded) until every other drone's state was heard, so that the first plans
  // already see the others (a late joiner still gets their committed trajectories later).
  const double wait_end = clock() + o.wait_peers_s;
  std::vector<traj::TrajectoryMsg> early;  // trajectories received while waiting
  while (liveness.knownPeers() < n - 1 && clock() < wait_end && !runtime::stopRequested()) {
    transport.waitForData(0.01);
    pollPeers(clock());
    for (auto& m : transport.poll(clock())) early.push_back(std::move(m));
  }
  const double t0 = clock();
  log(fmt::format("flying: {} of {} peers heard after {:.2f} s", liveness.knownPeers(), n - 1,
                  t0 - wall_start));

  swarm::Agent agent(aopt, spec.start, t0, &planner, [](const planner::PlanResult& r) {
    return r.timing.total_ms * 1e-3;  // measured wall time of the plan call
  });
  std::string reason = "running";
  std::vector<double> publish_lag_ms;
  std::uint64_t published = 0;
  int last_commits = -1;
  double last_end = 0.0, last_start = 0.0;
  double reached_s = -1.0;
  std::vector<traj::TrajectoryMsg> inbox = std::move(early);
  while (true) {
    double now = clock();
    if (runtime::stopRequested()) {
      reason = fmt::format("signal {}", runtime::stopSignal());
      break;
    }
    if (now - wall_start > o.timeout_s) {
      reason = "timeout";
      break;
    }
    for (auto& m : transport.poll(now)) inbox.push_back(std::move(m));
    pollPeers(now);
    std::vector<traj::TrajectoryMsg> out = agent.step(now, inbox);
    inbox.clear();
    for (auto& msg : out) {
      const double stamp = clock();
      publish_lag_ms.push_back((stamp - now) * 1e3);  // planning inside step() delays it
      msg.stamp_s = stamp;
      transport.publish(stamp, msg);
      ++published;
    }
    const auto& c = agent.committed();
    if (agent.stats().commits != last_commits || c.endTime() != last_end ||
        c.startTime() != last_start) {
      last_commits = agent.stats().commits;
      last_end = c.endTime();
      last_start = c.startTime();
      auto copy = std::make_shared<const traj::UniformBspline>(c);
      std::lock_guard<std::mutex> lock(shared.mutex);
      shared.reference = std::move(copy);
    }
    shared.agent_done.store(agent.phase() == swarm::AgentPhase::kDone);
    const double since = shared.at_goal_since.load();
    if (since >= 0.0 && reached_s < 0.0) {
      reached_s = since;
      log(fmt::format("reached the goal, at rest; lingering {:.1f} s", o.linger_s));
    }
    if (since < 0.0 && reached_s >= 0.0) reached_s = -1.0;  // pushed away again
    if (reached_s >= 0.0 && now - reached_s >= o.linger_s) {
      reason = "reached_goal";
      break;
    }
    transport.waitForData(0.005);
  }
  shared.failed.store(reason != "reached_goal");
  shared.quit.store(true);
  control_thread.join();
  log(fmt::format("exit: {}", reason));

  const auto& st = agent.stats();
  const auto& tc = transport.counters();
  const LatencySummary lat = transport.trajectoryLatency();
  const LatencySummary slat = transport.stateLatency();
  nlohmann::json j;
  j["id"] = o.id;
  j["exit_reason"] = reason;
  j["reached_goal"] = reason == "reached_goal";
  j["start_s"] = wall_start;
  j["flight_start_s"] = t0;
  j["reached_s"] = reached_s >= 0.0 ? nlohmann::json(reached_s) : nlohmann::json(nullptr);
  j["end_s"] = clock();
  j["wall_time_s"] = clock() - wall_start;
  j["cpu_s"] = cpuSecondsSelf() - cpu_start;
  j["final_position"] = {control.final_position.x(), control.final_position.y(),
                         control.final_position.z()};
  j["replans"] = st.replans;
  j["plan_failures"] = st.plan_failures;
  j["late_plans"] = st.late_plans;
  j["delay_check_failures"] = st.delay_check_failures;
  j["commits"] = st.commits;
  j["last_plan_failure"] = st.last_failure;
  j["emergency_stops"] = st.emergency_stops;
  j["detours"] = st.detours;
  j["events"] = nlohmann::json::array();
  for (const auto& e : st.events) j["events"].push_back({{"t", e.t_s}, {"kind", e.kind}});
  j["messages_rejected"] = agent.peers().rejected() + static_cast<int>(tc.rejected());
  j["messages_rejected_by_agent"] = agent.peers().rejected();
  j["messages_rejected_by_transport"] = tc.rejected();
  j["messages_rejected_by_reason"] = agent.peers().rejectedByReason();
  j["compute_ms"] = {{"median", median(st.compute_ms)},
                     {"p90", quantile(st.compute_ms, 0.9)},
                     {"p99", quantile(st.compute_ms, 0.99)},
                     {"count", st.compute_ms.size()}};
  j["compute_ms_samples"] = st.compute_ms;
  j["publish_lag_ms"] = {{"median", median(publish_lag_ms)},
                         {"p99", quantile(publish_lag_ms, 0.99)}};
  j["latency_ms"] = {{"count", lat.count},
                     {"p50", lat.p50_s * 1e3},
                     {"p99", lat.p99_s * 1e3},
                     {"max", lat.max_s * 1e3}};
  j["state_latency_ms"] = {{"count", slat.count},
                           {"p50", slat.p50_s * 1e3},
                           {"p99", slat.p99_s * 1e3},
                           {"max", slat.max_s * 1e3}};
  j["peers_lost"] = liveness.lostCount();
  j["peers_recovered"] = liveness.recoveredCount();
  j["lost_peer_ids"] = liveness.lostPeers();
  j["transport"] = {{"published", tc.published},
                    {"publish_failures", tc.publish_failures},
                    {"received", tc.received},
                    {"accepted", tc.accepted},
                    {"duplicates", tc.duplicates},
                    {"states_received", tc.states_received},
                    {"states_rejected", tc.states_rejected},
                    {"states_published", shared.states_published.load()},
                    {"state_write_failures", shared.state_write_failures.load()}};
  j["messages_published"] = published;
  j["jerk_integral_m2ps5"] = control.jerk_integral;
  j["max_tracking_error_m"] = control.max_tracking_error;
  j["max_control_lag_ms"] = control.max_lag_s * 1e3;
  j["injected_delay_ms"] = topt.delay.fixed_s * 1e3;
  j["injected_jitter_ms"] = topt.delay.jitter_s * 1e3;
  return j;
}

}  // namespace swarmplan::dds
