#include "swarmplan/dds/drone_control.h"

#include <algorithm>
#include <chrono>

#include "swarmplan/dds/message_codec.h"
#include "swarmplan/dds/swarm_topics.h"
#include "swarmplan/runtime/tracked_vehicle.h"

namespace swarmplan::dds {
namespace {

using Status = DroneStateMsg::Status;

void sleepS(double s) {
  if (s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(s));
}

DroneStateMsg stateMsg(int id, const runtime::TrackedVehicle& v, Status status) {
  DroneStateMsg m;
  m.agent_id = id;
  m.stamp_s = v.time();
  m.position_m = v.position();
  m.velocity_mps = v.velocity();
  m.status = status;
  return m;
}

/// At rest within the goal tolerance with a committed trajectory that ends there.
bool atRestAtGoal(const ControlSpec& c, const runtime::TrackedVehicle& v,
                  const ControlShared& shared) {
  return (v.position() - c.goal).norm() <= c.goal_tolerance_m &&
         v.velocity().norm() < c.at_rest_speed_mps && shared.agent_done.load();
}

/// The control loop: tracks the latest reference at the control rate and publishes the state
/// at the state rate until told to quit; then a last state (done, or stopped when it failed).
ControlResult runControl(const ControlSpec& c, StateWriter& writer, ControlShared& shared) {
  runtime::TrackedVehicle vehicle(c.vehicle, {}, c.start, c.start_s, c.control_rate_hz);
  const double h = vehicle.vehicle().periodS();
  const double state_period = 1.0 / c.state_rate_hz;
  double next_state_s = c.start_s;
  while (!shared.quit.load()) {
    std::shared_ptr<const traj::UniformBspline> ref;
    {
      std::lock_guard<std::mutex> lock(shared.mutex);
      ref = shared.reference;
    }
    vehicle.advanceTo(c.clock(), *ref);
    const bool at_goal = atRestAtGoal(c, vehicle, shared);
    if (!at_goal) {
      shared.at_goal_since.store(-1.0);
    } else if (shared.at_goal_since.load() < 0.0) {
      shared.at_goal_since.store(vehicle.time());
    }
    if (vehicle.time() >= next_state_s - 1e-9) {
      if (writer.write(stateMsg(c.id, vehicle, at_goal ? Status::kDone : Status::kFlying))) {
        shared.states_published.fetch_add(1);
      } else {
        shared.state_write_failures.fetch_add(1);
      }
      next_state_s = std::max(next_state_s + state_period, vehicle.time() - state_period);
    }
    sleepS(std::min(h, vehicle.time() + h - c.clock()));
  }
  const Status last = shared.failed.load() ? Status::kStopped : Status::kDone;
  if (writer.write(stateMsg(c.id, vehicle, last))) shared.states_published.fetch_add(1);
  ControlResult r;
  r.jerk_integral = vehicle.jerkIntegral();
  r.max_tracking_error = vehicle.maxTrackingError();
  r.max_lag_s = vehicle.maxLagS();
  r.final_position = vehicle.position();
  return r;
}

}  // namespace

StateWriter::StateWriter(const Participant& p)
    : topic_(p, swarmplan_msgs_msg_dds__DroneState__desc, kStateTopic, stateQos()),
      writer_(p, topic_, Qos(stateQos()).partition(p.publishPartition())) {}

bool StateWriter::write(const DroneStateMsg& m) {
  DroneStateSample sample{};
  encode(m, &sample);
  return writer_.write(&sample) == DDS_RETCODE_OK;
}

ControlThread::ControlThread(const ControlSpec& spec, StateWriter& writer, ControlShared& shared)
    : shared_(shared),
      thread_([this, spec, &writer] { result_ = runControl(spec, writer, shared_); }) {}

ControlThread::~ControlThread() {
  shared_.quit.store(true);
  if (thread_.joinable()) thread_.join();
}

ControlResult ControlThread::finish(bool failed) {
  shared_.failed.store(failed);
  shared_.quit.store(true);
  thread_.join();
  return result_;
}

}  // namespace swarmplan::dds
