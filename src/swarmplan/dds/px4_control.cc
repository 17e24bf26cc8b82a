#include "swarmplan/dds/px4_control.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <numbers>

#include "swarmplan/common/stats.h"
#include "swarmplan/dds/px4_link.h"
#include "swarmplan/runtime/px4_frame.h"
#include "swarmplan/runtime/stop_signal.h"

namespace swarmplan::dds {
namespace {

using Status = DroneStateMsg::Status;
using runtime::Px4Phase;

void sleepS(double s) {
  if (s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(s));
}

/// The loop's state between ticks.
struct Px4Loop {
  const ControlSpec& c;
  const Px4ControlSpec& px4;
  Px4Link& link;
  StateWriter& writer;
  ControlShared& shared;
  runtime::Px4LocalFrame frame;
  runtime::Px4Sequence sequence;
  runtime::TrackingError tracking;
  runtime::TrackingLag lag;
  double jerk_integral = 0.0;
  double yaw_enu = std::numbers::pi / 2.0;  // north, as PX4 starts (see streamSetpoint)
  bool have_state = false;
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero();
  double next_state_s = 0.0;
  bool landing = false;
  bool frame_placed = false;
  Px4Phase last_phase = Px4Phase::kConnecting;
  double quit_s = 0.0;
  double last_tick_s = -1.0;

  Status status(bool at_goal) const {
    if (sequence.failed()) return Status::kStopped;
    if (sequence.phase() != Px4Phase::kTracking) {
      return sequence.phase() == Px4Phase::kLanding || sequence.phase() == Px4Phase::kLanded
                 ? Status::kDone
                 : Status::kIdle;
    }
    return at_goal ? Status::kDone : Status::kFlying;
  }

  void publishState(double now, Status st) {
    if (!have_state) return;
    DroneStateMsg m;
    m.agent_id = c.id;
    m.stamp_s = now;
    m.position_m = position;
    m.velocity_mps = velocity;
    m.status = st;
    if (writer.write(m)) {
      shared.states_published.fetch_add(1);
    } else {
      shared.state_write_failures.fetch_add(1);
    }
  }

  void takeInputs(double now) {
    const Px4Inputs in = link.poll(now);
    for (const auto& o : in.odometry) {
      sequence.onOdometry(o);
      position = frame.toWorld(o.position_ned);
      velocity = runtime::nedToEnu(o.velocity_ned);
      have_state = true;
    }
    for (const auto& s : in.status) sequence.onStatus(s, now);
    for (const auto& a : in.acks) sequence.onAck(a, now);
  }

  /// The setpoint of this tick: the climb, or the committed trajectory (with its figures).
  void streamSetpoint(double now) {
    if (sequence.phase() != Px4Phase::kTracking) {
      link.sendSetpoint(
          runtime::holdSetpoint(frame.toWorld(sequence.climbSetpointNed(now)), frame, yaw_enu));
      return;
    }
    std::shared_ptr<const traj::UniformBspline> ref;
    {
      std::lock_guard<std::mutex> lock(shared.mutex);
      ref = shared.reference;
    }
    // The trajectory has no yaw: the heading is held (yaw_speed_mps infinite) so that no turn
    // of the vehicle disturbs its tracking.
    link.sendSetpoint(runtime::sampleSetpoint(*ref, now + px4.setpoint_lead_s, frame, &yaw_enu,
                                              std::numeric_limits<double>::infinity()));
    const double error = (position - ref->position(now)).norm();
    tracking.add(error);
    lag.add(now, position, ref);
    if (error > px4.tracking_bound_m) {
      shared.tracking_error_m.store(error);
      shared.tracking_exceeded.store(true);
    }
    if (last_tick_s >= 0.0) jerk_integral += ref->jerk(now).squaredNorm() * (now - last_tick_s);
  }

  void noteReadiness() {
    if (sequence.phase() == Px4Phase::kTracking && !shared.vehicle_ready.load()) {
      {
        std::lock_guard<std::mutex> lock(shared.mutex);
        shared.ready_position = position;
      }
      shared.vehicle_ready.store(true);
    }
    if (sequence.failed() && !shared.vehicle_failed.load()) {
      {
        std::lock_guard<std::mutex> lock(shared.mutex);
        shared.vehicle_error =
            fmt::format("PX4 instance {} ({}): {}", px4.instance, link.prefix(), sequence.error());
      }
      shared.vehicle_failed.store(true);
    }
  }

  bool atRestAtGoal() const {
    return sequence.phase() == Px4Phase::kTracking &&
           (position - c.goal).norm() <= c.goal_tolerance_m &&
           velocity.norm() < px4.at_rest_speed_mps && shared.agent_done.load();
  }

  /// One tick; false once the loop is over (quit and landed, or the landing timed out).
  bool tick(double now) {
    takeInputs(now);
    if (shared.quit.load() && !landing) {
      landing = true;
      quit_s = now;
      sequence.land(now);
    }
    for (const auto& cmd : sequence.step(now)) link.sendCommand(cmd);
    if (sequence.phase() != last_phase) {  // into the agent's log
      last_phase = sequence.phase();
      fmt::print(stderr, "[px4 {} t={:.2f}] {}{}\n", px4.instance, now,
                 runtime::toString(last_phase),
                 sequence.failed() ? ": " + sequence.error() : std::string());
    }
    if (sequence.phase() == Px4Phase::kClimbing && !frame_placed) {
      // Armed on the ground under its start: the local frame is placed there (and the start,
      // in it, is where the climb goes).
      frame = runtime::Px4LocalFrame::under(c.start, px4.ground_z, sequence.groundNed());
      sequence.setStart(frame.toLocal(c.start));
      frame_placed = true;
    }
    noteReadiness();
    if (sequence.streaming()) streamSetpoint(now);
    const bool at_goal = atRestAtGoal();
    if (!at_goal) {
      shared.at_goal_since.store(-1.0);
    } else if (shared.at_goal_since.load() < 0.0) {
      shared.at_goal_since.store(now);
    }
    if (now >= next_state_s) {
      publishState(now, status(at_goal));
      next_state_s = std::max(next_state_s + 1.0 / c.state_rate_hz, now - 1.0 / c.state_rate_hz);
    }
    last_tick_s = now;
    const bool gave_up = landing && now - quit_s > px4.sequence.land_timeout_s + 5.0;
    return !(landing && (sequence.finished() || gave_up));
  }
};

ControlResult runPx4Control(const ControlSpec& c, const Px4ControlSpec& px4, Px4Link& link,
                            StateWriter& writer, ControlShared& shared) {
  const runtime::Px4LocalFrame frame = runtime::Px4LocalFrame::under(c.start, px4.ground_z);
  Px4Loop loop{c,
               px4,
               link,
               writer,
               shared,
               frame,
               runtime::Px4Sequence(px4.sequence, frame.toLocal(c.start), c.clock()),
               {},
               {}};
  const double period = 1.0 / std::max(px4.setpoint_rate_hz, 1.0);
  double next = c.clock();
  while (loop.tick(c.clock())) {
    next += period;
    const double now = c.clock();
    if (next < now - period) next = now;  // fell behind: do not burst
    sleepS(next - now);
  }
  loop.publishState(
      c.clock(), loop.sequence.failed() || shared.failed.load() ? Status::kStopped : Status::kDone);
  ControlResult r;
  r.jerk_integral = loop.jerk_integral;
  r.max_tracking_error = loop.tracking.max();
  r.p99_tracking_error = loop.tracking.p99();
  r.tracking_samples = loop.tracking.count();
  r.final_position = loop.position;
  r.land_start_s = loop.landing ? loop.quit_s : -1.0;
  r.tracking_lag_s = loop.lag.estimateS();
  r.ack_round_trips_s = loop.sequence.ackRoundTripsS();
  return r;
}

}  // namespace

std::optional<std::string> waitForVehicle(ControlShared& shared, double ready_timeout_s,
                                          const RuntimeClock& clock) {
  const double end = clock() + ready_timeout_s;
  while (!shared.vehicle_ready.load()) {
    if (shared.vehicle_failed.load()) {
      std::lock_guard<std::mutex> lock(shared.mutex);
      return shared.vehicle_error;
    }
    if (runtime::stopRequested()) return fmt::format("signal {}", runtime::stopSignal());
    if (clock() > end) {
      return fmt::format("PX4 not ready (armed, at the start) within {:.0f} s", ready_timeout_s);
    }
    sleepS(0.02);
  }
  return std::nullopt;
}

void addPx4Counters(const Px4ControlSpec& px4, const ControlResult& r, ControlShared& shared,
                    nlohmann::json* j) {
  (*j)["tracking_error_m"] = {{"max", r.max_tracking_error},
                              {"p99", r.p99_tracking_error},
                              {"samples", r.tracking_samples},
                              {"bound", px4.tracking_bound_m}};
  (*j)["land_start_s"] = r.land_start_s;
  (*j)["tracking_lag_ms"] =
      r.tracking_lag_s < 0.0 ? nlohmann::json(nullptr) : nlohmann::json(r.tracking_lag_s * 1e3);
  (*j)["command_ack_ms"] = {{"median", median(r.ack_round_trips_s) * 1e3},
                            {"count", r.ack_round_trips_s.size()}};
  (*j)["px4_instance"] = px4.instance;
  std::lock_guard<std::mutex> lock(shared.mutex);
  (*j)["vehicle_error"] =
      shared.vehicle_failed.load() ? nlohmann::json(shared.vehicle_error) : nlohmann::json(nullptr);
}

Px4ControlThread::Px4ControlThread(const ControlSpec& spec, const Px4ControlSpec& px4,
                                   const Participant& participant, StateWriter& writer,
                                   ControlShared& shared)
    : shared_(shared) {
  shared_.vehicle_ready.store(false);
  auto link = std::make_shared<Px4Link>(participant, px4.instance, px4.ns);
  thread_ = std::thread([this, spec, px4, link, &writer] {
    result_ = runPx4Control(spec, px4, *link, writer, shared_);
  });
}

Px4ControlThread::~Px4ControlThread() {
  shared_.quit.store(true);
  if (thread_.joinable()) thread_.join();
}

ControlResult Px4ControlThread::finish(bool failed) {
  shared_.failed.store(failed);
  shared_.quit.store(true);
  thread_.join();
  return result_;
}

}  // namespace swarmplan::dds
