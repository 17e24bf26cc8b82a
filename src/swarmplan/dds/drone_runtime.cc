#include "swarmplan/dds/drone_runtime.h"

#include "swarmplan/common/atomic_file.h"
#include "swarmplan/dds/writer_claims.h"

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <csignal>
#include <cmath>
#include <map>
#include <memory>
#include <optional>

#include "swarmplan/common/check.h"
#include "swarmplan/common/stats.h"
#include "swarmplan/config/config_error.h"
#include "swarmplan/dds/clock.h"
#include "swarmplan/dds/dds_transport.h"
#include "swarmplan/dds/drone_control.h"
#include "swarmplan/dds/drone_counters.h"
#include "swarmplan/dds/peer_watch.h"
#include "swarmplan/dds/px4_link.h"
#include "swarmplan/planner/planner.h"
#include "swarmplan/runtime/drone_outcome.h"
#include "swarmplan/runtime/lost_peer_hold.h"
#include "swarmplan/runtime/peer_liveness.h"
#include "swarmplan/runtime/stop_signal.h"
#include "swarmplan/setup/agent_stats_json.h"
#include "swarmplan/setup/delay_parameters.h"
#include "swarmplan/setup/drone_options.h"
#include "swarmplan/setup/world_maps.h"
#include "swarmplan/swarm/agent.h"

namespace swarmplan::dds {
namespace {

using Status = DroneStateMsg::Status;

// --- Stage 1: setupDrone ---

/// Delay injection from the scenario's network section: fixed delay + uniform jitter bounded
/// like the simulator's (a normal jitter's bound is 3 sigma, setup::maxNetworkDelayS).
DdsTransportOptions transportOptions(const config::Scenario& s, int id) {
  DdsTransportOptions topt;
  topt.agent_id = id;
  topt.delay.fixed_s = s.network.delay_ms * 1e-3;
  topt.delay.jitter_s = std::max(0.0, setup::maxNetworkDelayS(s.network) - topt.delay.fixed_s);
  topt.delay.seed = (s.network.seed * 0x9E3779B97F4A7C15ULL) ^ static_cast<std::uint64_t>(id);
  return topt;
}

/// The DDS domain of the drone's PX4 bridge, nullopt without PX4.
std::optional<int> px4Domain(const DroneRuntimeOptions& o) {
  if (!o.px4) return std::nullopt;
  return o.px4->domain >= 0 ? o.px4->domain : o.participant.domain_id;
}

/// What setupDrone makes: the ground-truth maps and the planner on them, the Agent's options
/// (setup/, with this process's planning budget) and the DDS endpoints.
struct DroneSetup {
  DroneSetup(const config::Scenario& s, const DroneRuntimeOptions& o)
      : maps(setup::buildMaps(s)),
        planner(setup::plannerOptions(s), maps.inflated.get(), maps.esdf.get(),
                [] { return steadyClockS(); }),
        agent_options(setup::agentOptions(s, o.id)),
        transport_options(transportOptions(s, o.id)),
        participants(o.participant, px4Domain(o)),
        transport(participants.swarm(), transport_options),
        state_writer(participants.swarm()) {
    planner.setCheckField(maps.exact.get());
    agent_options.plan_budget_s = o.plan_budget_s;
    agent_options.cpu_clock = threadCpuS;
    // Every clock message is held at least the injected fixed delay after DDS delivered it, so
    // that is the estimator's d_min (0 without injection: nothing is assumed of the network).
    agent_options.clock.min_delay_s = transport_options.delay.fixed_s;
  }
  setup::WorldMaps maps;
  planner::Planner planner;
  swarm::AgentOptions agent_options;
  DdsTransportOptions transport_options;
  DroneParticipants participants;  // the swarm's and, PX4 on a domain of its own, the PX4 link's
  DdsTransport transport;
  StateWriter state_writer;
};

std::unique_ptr<DroneSetup> setupDrone(const config::Scenario& s, const DroneRuntimeOptions& o,
                                       const DroneLog& log) {
  requireDdsSupport(s);
  SP_CHECK(o.id >= 0 && o.id < static_cast<int>(s.agents.size()),
           "agent id {} not in [0, {}] of scenario {}", o.id, s.agents.size() - 1, s.name);
  SP_CHECK(o.state_rate_hz >= 20.0 && o.state_rate_hz <= s.simulation.control_rate_hz,
           "state rate {} Hz must be in [20, control rate {}]", o.state_rate_hz,
           s.simulation.control_rate_hz);
  auto d = std::make_unique<DroneSetup>(s, o);
  if (s.network.loss_probability > 0.0) {
    log(fmt::format("network.loss_probability {} is not injected by the DDS runtime",
                    s.network.loss_probability));
  }
  return d;
}

// --- The control thread (drone_control.h) ---

/// The control thread's spec from the scenario and the options.
ControlSpec controlSpec(const config::Scenario& s, const DroneRuntimeOptions& o, double start_s) {
  ControlSpec c;
  c.id = o.id;
  c.start = s.agents[static_cast<std::size_t>(o.id)].start;
  c.goal = s.agents[static_cast<std::size_t>(o.id)].goal;
  c.vehicle.mass_kg = s.vehicle.mass_kg;
  c.vehicle.inertia_kgm2 = s.vehicle.inertia_kgm2;
  c.start_s = start_s;
  c.control_rate_hz = s.simulation.control_rate_hz;
  c.state_rate_hz = o.state_rate_hz;
  c.goal_tolerance_m = s.simulation.goal_tolerance_m;
  c.at_rest_speed_mps = o.at_rest_speed_mps;
  c.clock = RuntimeClock{o.epoch_s};
  return c;
}

// --- Stage 2: waitForPeers ---

/// Start-up: waits (bounded) until every other drone's state was heard, so that the first plans
/// already see the others (a late joiner still gets their committed trajectories later).
/// Returns the trajectories received while waiting.
std::vector<traj::TrajectoryMsg> waitForPeers(PeerWatch& peers, double wait_s, RuntimeClock clock) {
  const double wait_end = clock() + wait_s;
  std::vector<traj::TrajectoryMsg> early;
  while (peers.liveness.knownPeers() < peers.drones - 1 && clock() < wait_end &&
         !runtime::stopRequested()) {
    peers.transport.waitForData(0.01);
    peers.poll(clock());
    for (auto& m : peers.transport.poll(clock())) early.push_back(std::move(m));
  }
  return early;
}

/// Clock pings and pongs (swarm/clock_sync.h), on a time read after the take from DDS, not the
/// loop's: a message taken is held from that time (so at least the injected delay after it
/// arrived) and t2 / t4 are stamped with it (at or after its release), the ping's t1 is taken
/// before it is sent and a pong's t3 when handed to DDS, so every apparent one-way delay is at
/// least d_min. (With the loop's time, read up to milliseconds before the take on a loaded
/// machine, a message that arrived after it was held from before its arrival: bounds broke by up
/// to 1.8 ms in namespace launches of circle10.)
void exchangeClocks(swarm::Agent& agent, PeerWatch& peers, RuntimeClock clock) {
  double t = 0.0;
  std::vector<swarm::ClockMsg> inbox = peers.transport.pollClock(clock, &t);
  for (swarm::ClockMsg& m : agent.clockStep(t, inbox)) {
    if (m.kind == swarm::ClockMsg::Kind::kPong) m.t3_s = clock();
    peers.transport.publishClock(m);
  }
}

/// Start-up, second part (docs/design.md section 4, "Clocks that disagree": the first plan):
/// exchanges clock pings and pongs until every peer heard has an estimate, bounded by wait_s, so
/// that no first plan reads a peer on a clock not measured yet; a peer beyond
/// agent.clock_offset_limit_ms is then found before anything flies (flyLoop's first check).
/// A drone that found one answers pings two ping periods longer, so that its peers measure it
/// too before it stops (else one that pings later would never hear it). Its hover at the start
/// is published first (Agent::announce). Trajectories received meanwhile go to `early`. Returns
/// the peers heard but not measured.
int waitForClocks(swarm::Agent& agent, PeerWatch& peers, std::vector<traj::TrajectoryMsg>& early,
                  double wait_s, RuntimeClock clock) {
  const double wait_end = clock() + wait_s;
  const auto unmeasured = [&] {
    return peers.liveness.knownPeers() - static_cast<int>(agent.clockSync().estimates().size());
  };
  double answer_until = -1.0;  // set once a peer is found beyond the limit
  // Its hover at the start, so that a peer that flies already plans around it while it waits.
  for (auto& msg : agent.announce(clock())) {
    msg.stamp_s = clock();
    peers.transport.publish(msg.stamp_s, msg);
  }
  while (((unmeasured() > 0 && clock() < wait_end) || clock() < answer_until) &&
         !runtime::stopRequested()) {
    const double now = clock();
    exchangeClocks(agent, peers, clock);
    if (answer_until < 0.0 && agent.clockSync().firstBeyond()) {
      answer_until = now + 2.0 * agent.clockSync().options().ping_period_s;
    }
    peers.transport.waitForData(0.005);
    peers.poll(clock());
    for (auto& m : peers.transport.poll(clock())) early.push_back(std::move(m));
  }
  return std::max(0, unmeasured());
}

// --- Stage 3: flyLoop ---

/// Why the drone must stop now (signal, timeout), if it must.
std::optional<std::string> stopReason(double now, double start_s, double timeout_s) {
  if (runtime::stopRequested()) return fmt::format("signal {}", runtime::stopSignal());
  if (now - start_s > timeout_s) return "timeout";
  return std::nullopt;
}

/// Hands the Agent's committed trajectory to the control thread whenever it changed.
class ReferenceHandover {
 public:
  void update(const swarm::Agent& agent, ControlShared& shared) {
    const auto& c = agent.committed();
    if (agent.stats().commits == last_commits_ && c.endTime() == last_end_ &&
        c.startTime() == last_start_) {
      return;
    }
    last_commits_ = agent.stats().commits;
    last_end_ = c.endTime();
    last_start_ = c.startTime();
    auto copy = std::make_shared<const traj::UniformBspline>(c);
    std::lock_guard<std::mutex> lock(shared.mutex);
    shared.reference = std::move(copy);
  }

 private:
  int last_commits_ = -1;
  double last_end_ = 0.0, last_start_ = 0.0;
};

/// One planning step at `now`: takes what DDS delivered, steps the Agent (planning runs inside)
/// and publishes what it publishes, stamped when handed to DDS.
void planningStep(swarm::Agent& agent, PeerWatch& peers, std::vector<traj::TrajectoryMsg>& inbox,
                  double now, RuntimeClock clock, FlightEnd& f) {
  for (auto& m : peers.transport.poll(now)) {
    if (peers.px4) peers.holds.onTrajectory(m);
    inbox.push_back(std::move(m));
  }
  peers.poll(now);
  for (auto& m : peers.held) inbox.push_back(std::move(m));
  peers.held.clear();
  // The audit (swarm/peer_audit.h): what each peer says against what it does.
  const std::size_t flags_before = agent.audit().flags().size();
  for (const DroneStateMsg& st : peers.fresh) {
    agent.onPeerState(st.agent_id, st.stamp_s, st.position_m, now);
  }
  peers.fresh.clear();
  for (const int id : peers.transport.takeContested()) agent.onTwoWriters(id, now);
  exchangeClocks(agent, peers, clock);
  std::vector<traj::TrajectoryMsg> out = agent.step(now, inbox);
  inbox.clear();
  const auto& flags = agent.audit().flags();
  for (std::size_t i = flags_before; i < flags.size(); ++i) {
    peers.log(fmt::format("peer {} flagged ({}): its trajectories stay obstacles, it is not given "
                          "way to",
                          flags[i].id, enumName(flags[i].reason)));
  }
  for (auto& msg : out) {
    const double stamp = clock();
    f.publish_lag_ms.push_back((stamp - now) * 1e3);  // planning inside step() delays it
    msg.stamp_s = stamp;
    peers.transport.publish(stamp, msg);
    ++f.published;
  }
}

/// Follows the control thread's at-rest time; true once the drone lingered long enough there.
bool lingeredAtGoal(const ControlShared& shared, double now, double linger_s, const DroneLog& log,
                    FlightEnd& f) {
  const double since = shared.at_goal_since.load();
  if (since >= 0.0 && f.reached_s < 0.0) {
    f.reached_s = since;
    log(fmt::format("reached the goal, at rest; lingering {:.1f} s", linger_s));
  }
  if (since < 0.0 && f.reached_s >= 0.0) f.reached_s = -1.0;  // pushed away again
  return f.reached_s >= 0.0 && now - f.reached_s >= linger_s;
}

FlightEnd flyLoop(swarm::Agent& agent, PeerWatch& peers, std::vector<traj::TrajectoryMsg> inbox,
                  ControlShared& shared, const DroneRuntimeOptions& o, double start_s) {
  const RuntimeClock clock{o.epoch_s};
  FlightEnd f;
  ReferenceHandover handover;
  while (true) {
    const double now = clock();
    const auto block = agent.audit().goalBlocked();
    const double blocked_s = block ? now - block->since_s : 0.0;
    if (block && f.reached_s < 0.0 &&
        blocked_s >= agent.options().audit.blocked_after_s) {  // a peer keeps it from its goal
      f.reason = "blocked";
      f.detail = fmt::format("goal blocked by drone {} for {:.0f} s", block->id, blocked_s);
      break;
    }
    if (const auto& off = agent.clockSync().firstBeyond(); off && f.reached_s < 0.0) {
      // Not flown on: the clocks of this swarm disagree beyond what it was deployed for.
      f.reason = "clock_offset";
      f.detail = fmt::format(
          "clock of drone {} is {:.0f} ± {:.0f} ms off this drone's, beyond "
          "agent.clock_offset_limit_ms {:.0f} ms (synchronize the clocks: docs/design.md, "
          "\"Clocks that disagree\")",
          off->peer, off->estimate.offset_s * 1e3, off->estimate.bound_s * 1e3,
          agent.clockSync().options().offset_limit_s * 1e3);
      break;
    }
    if (auto stop = stopReason(now, start_s, o.timeout_s)) {
      f.reason = *stop;
      if (f.reason == "timeout" && block && f.reached_s < 0.0) {
        f.reason = "blocked";
        f.detail = fmt::format("goal blocked by drone {} for {:.0f} s (at the timeout)",
                               block->id, blocked_s);
      } else if (f.reason == "timeout") {
        f.detail = fmt::format("not at its goal after --timeout-s {:g} s", o.timeout_s);
      } else if (f.reached_s < 0.0) {
        f.detail = fmt::format("stopped by {} short of its goal", f.reason);
      }
      break;
    }
    if (shared.vehicle_failed.load()) {
      f.reason = "vehicle_failed";
      break;
    }
    if (shared.tracking_exceeded.exchange(false) && now >= f.next_tracking_brake_s) {
      f.next_tracking_brake_s = now + 2.0;  // at most one per 2 s
      ++f.tracking_brakes;
      const bool braked = agent.onTrajectoryUnsafe(now, now);
      peers.log(fmt::format("tracking error {:.2f} m above the bound {:.2f} m: {}",
                            shared.tracking_error_m.load(), o.px4->tracking_bound_m,
                            braked ? "braking (peers are told)" : "replanning"));
    }
    planningStep(agent, peers, inbox, now, clock, f);
    handover.update(agent, shared);
    shared.agent_done.store(agent.phase() == swarm::AgentPhase::kDone);
    if (lingeredAtGoal(shared, now, o.linger_s, peers.log, f) && (!o.px4 || peers.settled())) {
      f.reason = "reached_goal";
      break;
    }
    peers.transport.waitForData(0.005);
  }
  return f;
}

}  // namespace

void requireDdsSupport(const config::Scenario& s) {
  if (s.perception.enabled) {
    throw config::ConfigError(fmt::format(
        "{}: perception.enabled: on is not supported by the DDS runtime (use swarmplan sim)",
        s.source_file));
  }
}

nlohmann::json runDrone(const config::Scenario& scenario, const DroneRuntimeOptions& o) {
  const RuntimeClock clock{o.epoch_s};
  DroneTimes times;
  times.start_s = clock();
  times.cpu_start_s = cpuSecondsSelf();
  const DroneLog log{o.id, o.verbose, clock};
  config::Scenario s = scenario;  // PX4: the tracking bound widens the drone's plans everywhere
  if (o.px4) s.vehicle.tracking_bound_m = o.px4->tracking_bound_m;
  const std::unique_ptr<DroneSetup> d = setupDrone(s, o, log);
  if (!o.participant_file.empty()) {  // the launcher pins this drone's id to its participant
    dds_guid_t guid{};
    if (dds_get_guid(d->participants.swarm().handle(), &guid) == DDS_RETCODE_OK) {
      writeFileAtomically(o.participant_file, guidHex(guid) + "\n");
    }
  }
  const auto& spec = s.agents[static_cast<std::size_t>(o.id)];

  ControlShared shared;
  shared.reference = std::make_shared<const traj::UniformBspline>(
      std::vector<Vec3>(4, spec.start), times.start_s, d->agent_options.knot_span_s);
  std::optional<ControlThread> simulated;
  std::optional<Px4ControlThread> px4;
  if (o.px4) {
    px4.emplace(controlSpec(s, o, times.start_s), *o.px4, d->participants.px4(), d->state_writer,
                shared);
  } else {
    simulated.emplace(controlSpec(s, o, times.start_s), d->state_writer, shared);
  }
  const int n = static_cast<int>(s.agents.size());
  PeerWatch peers{d->transport,
                  runtime::PeerLiveness(o.peer_timeout_s),
                  n,
                  o.peer_timeout_s,
                  log,
                  o.px4.has_value(),
                  runtime::LostPeerHolds(o.px4_hold_margin_m, s.vehicle.planningRadiusM()),
                  {},
                  {},
                  {}};
  Vec3 start = spec.start;
  if (o.px4) {
    log(fmt::format("PX4 instance {}: connecting, arming, climbing to the start", o.px4->instance));
    if (const auto stop = waitForVehicle(shared, o.px4_ready_timeout_s, clock)) {
      const ControlResult r = px4->finish(true);
      log(fmt::format("exit: {}", *stop));
      const bool stopped = runtime::stopRequested();
      nlohmann::json j = {
          {"id", o.id},
          {"vehicle", "px4"},
          {"exit_reason", stopped ? *stop : std::string("vehicle_failed")},
          {"vehicle_error", stopped ? nlohmann::json(nullptr) : nlohmann::json(*stop)},
          {"final_position", {r.final_position.x(), r.final_position.y(), r.final_position.z()}},
          {"cpu_s", cpuSecondsSelf() - times.cpu_start_s}};
      addOutcome(stopped ? runtime::DroneOutcome::kStopped : runtime::DroneOutcome::kVehicleFailed,
                 &j);
      return j;
    }
    std::lock_guard<std::mutex> lock(shared.mutex);
    start = shared.ready_position;  // where PX4 holds it: the Agent's first point A
    log(fmt::format("PX4 at the start ({:.2f} m off), waiting for the others",
                    (start - spec.start).norm()));
  }
  std::vector<traj::TrajectoryMsg> early = waitForPeers(peers, o.wait_peers_s, clock);
  times.flight_start_s = clock();
  log(fmt::format("flying: {} of {} peers heard after {:.2f} s", peers.liveness.knownPeers(), n - 1,
                  times.flight_start_s - times.start_s));

  swarm::Agent agent(d->agent_options, start, times.flight_start_s, &d->planner,
                     [](const planner::PlanResult& r) {
                       return r.timing.total_ms * 1e-3;  // measured wall time of the plan call
                     });
  const double clock_wait_start_s = clock();
  const int unmeasured = waitForClocks(agent, peers, early, o.wait_peers_s, clock);
  const double clock_wait_s = clock() - clock_wait_start_s;
  log(unmeasured == 0
          ? fmt::format("clocks: every peer heard measured after {:.2f} s", clock_wait_s)
          : fmt::format("clocks: {} peer(s) not measured after {:.2f} s: read widened by "
                        "agent.clock_offset_limit_ms until they are",
                        unmeasured, clock_wait_s));
  const FlightEnd f = flyLoop(agent, peers, std::move(early), shared, o, times.start_s);
  const bool failed = f.reason != "reached_goal";
  const ControlResult control_result = px4 ? px4->finish(failed) : simulated->finish(failed);
  log(f.detail.empty() ? fmt::format("exit: {}", f.reason)
                       : fmt::format("exit: {}: {}", f.reason, f.detail));
  nlohmann::json j = finishCounters(o, agent, d->transport, d->transport_options, peers, f,
                                    control_result, shared, times);
  j["clock_offset_ms"] = o.clock_offset_ms;  // injected (agent --clock-offset-ms)
  j["clock_sync_wait_s"] = clock_wait_s;
  j["clock_unmeasured_at_start"] = unmeasured;
  return j;
}

}  // namespace swarmplan::dds
