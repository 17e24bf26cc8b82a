#include "swarmplan/dds/px4_link.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "idl/px4_msgs.h"
#include "swarmplan/common/check.h"
#include "swarmplan/dds/qos.h"

namespace swarmplan::dds {
namespace {

namespace rp = runtime::px4;
// The constants of runtime/px4_offboard.h are PX4's (msg/px4/*.msg).
static_assert(rp::kCmdNavLand == px4_msgs_msg_VehicleCommand_Constants_VEHICLE_CMD_NAV_LAND);
static_assert(rp::kCmdDoSetMode == px4_msgs_msg_VehicleCommand_Constants_VEHICLE_CMD_DO_SET_MODE);
static_assert(rp::kCmdArmDisarm ==
              px4_msgs_msg_VehicleCommand_Constants_VEHICLE_CMD_COMPONENT_ARM_DISARM);
static_assert(rp::kResultAccepted ==
              px4_msgs_msg_VehicleCommandAck_Constants_VEHICLE_CMD_RESULT_ACCEPTED);
static_assert(rp::kResultTemporarilyRejected ==
              px4_msgs_msg_VehicleCommandAck_Constants_VEHICLE_CMD_RESULT_TEMPORARILY_REJECTED);
static_assert(rp::kResultInProgress ==
              px4_msgs_msg_VehicleCommandAck_Constants_VEHICLE_CMD_RESULT_IN_PROGRESS);
static_assert(rp::kArmingStateArmed == px4_msgs_msg_VehicleStatus_Constants_ARMING_STATE_ARMED);
static_assert(rp::kArmingStateDisarmed ==
              px4_msgs_msg_VehicleStatus_Constants_ARMING_STATE_DISARMED);
static_assert(rp::kNavStateOffboard ==
              px4_msgs_msg_VehicleStatus_Constants_NAVIGATION_STATE_OFFBOARD);
static_assert(rp::kNavStateAutoLand ==
              px4_msgs_msg_VehicleStatus_Constants_NAVIGATION_STATE_AUTO_LAND);

Qos px4Qos() { return Qos().bestEffort().keepLast(1).volatileDurability(); }
Qos px4InQos(int depth) { return Qos().bestEffort().keepLast(depth).volatileDurability(); }

void put(float* dst, const Vec3& v) {
  for (int i = 0; i < 3; ++i) dst[i] = static_cast<float>(v[i]);
}
Vec3 get(const float* src) { return {src[0], src[1], src[2]}; }

}  // namespace

std::string px4TopicPrefix(int instance, const std::string& ns) {
  if (!ns.empty()) return fmt::format("rt/{}/fmu/", ns);
  return instance == 0 ? std::string("rt/fmu/") : fmt::format("rt/px4_{}/fmu/", instance);
}

runtime::Px4Odometry decodeOdometry(const px4_msgs_msg_dds__VehicleOdometry_& m,
                                    double received_s) {
  runtime::Px4Odometry o;
  o.received_s = received_s;
  o.position_ned = get(m.position);
  o.velocity_ned = get(m.velocity);
  return o;
}

runtime::Px4Status decodeStatus(const px4_msgs_msg_dds__VehicleStatus_& m) {
  runtime::Px4Status s;
  s.arming_state = m.arming_state;
  s.nav_state = m.nav_state;
  s.failsafe = m.failsafe;
  s.pre_flight_checks_pass = m.pre_flight_checks_pass;
  return s;
}

runtime::Px4Ack decodeAck(const px4_msgs_msg_dds__VehicleCommandAck_& m) {
  return {m.command, m.result};
}

int defaultPx4Domain(int swarm_domain, bool secured) {
  if (!secured) return swarm_domain;
  return swarm_domain < 230 ? swarm_domain + 1 : swarm_domain - 1;
}

namespace {

std::optional<Participant> px4Participant(const ParticipantOptions& swarm,
                                          std::optional<int> px4_domain) {
  if (!px4_domain || *px4_domain == swarm.domain_id) {
    if (px4_domain && swarm.security.enabled()) {
      throw UsageError(fmt::format(
          "PX4 on the swarm's DDS domain {} with DDS Security: PX4's bridge has no security and "
          "Cyclone DDS cannot hold secured and unsecured participants in one domain; put PX4 on "
          "another domain (--px4-domain, PX4's UXRCE_DDS_DOM_ID), or fly --insecure",
          swarm.domain_id));
    }
    return std::nullopt;
  }
  return Participant(ParticipantOptions{*px4_domain, swarm.config, {}});
}

}  // namespace

DroneParticipants::DroneParticipants(const ParticipantOptions& swarm, std::optional<int> px4_domain)
    : swarm_(swarm), px4_(px4Participant(swarm, px4_domain)) {}

Px4Link::Px4Link(const Participant& p, int instance, const std::string& ns)
    : prefix_(px4TopicPrefix(instance, ns)),
      target_system_(instance + 1),
      mode_topic_(p, px4_msgs_msg_dds__OffboardControlMode__desc,
                  prefix_ + "in/offboard_control_mode", px4Qos()),
      setpoint_topic_(p, px4_msgs_msg_dds__TrajectorySetpoint__desc,
                      prefix_ + "in/trajectory_setpoint", px4Qos()),
      command_topic_(p, px4_msgs_msg_dds__VehicleCommand__desc, prefix_ + "in/vehicle_command",
                     px4Qos()),
      odometry_topic_(p, px4_msgs_msg_dds__VehicleOdometry__desc, prefix_ + "out/vehicle_odometry",
                      px4Qos()),
      status_topic_(p, px4_msgs_msg_dds__VehicleStatus__desc, prefix_ + "out/vehicle_status_v2",
                    px4Qos()),
      ack_topic_(p, px4_msgs_msg_dds__VehicleCommandAck__desc,
                 prefix_ + "out/vehicle_command_ack_v1", px4Qos()),
      mode_writer_(p, mode_topic_, px4Qos()),
      setpoint_writer_(p, setpoint_topic_, px4Qos()),
      command_writer_(p, command_topic_, px4InQos(8)),
      odometry_reader_(p, odometry_topic_, px4InQos(16)),
      status_reader_(p, status_topic_, px4InQos(8)),
      ack_reader_(p, ack_topic_, px4InQos(16)) {}

bool Px4Link::sendSetpoint(const runtime::Px4Setpoint& s) {
  px4_msgs_msg_dds__OffboardControlMode_ mode{};
  mode.timestamp = 0;  // PX4 stamps it on receipt
  mode.position = true;
  mode.velocity = true;
  mode.acceleration = true;
  px4_msgs_msg_dds__TrajectorySetpoint_ sp{};
  sp.timestamp = 0;
  put(sp.position, s.position_ned);
  put(sp.velocity, s.velocity_ned);
  put(sp.acceleration, s.acceleration_ned);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (float& j : sp.jerk) j = nan;  // for logging only
  sp.yaw = static_cast<float>(s.yaw_ned);
  sp.yawspeed = nan;
  const bool ok = mode_writer_.write(&mode) == DDS_RETCODE_OK;
  return setpoint_writer_.write(&sp) == DDS_RETCODE_OK && ok;
}

bool Px4Link::sendCommand(const runtime::Px4Command& c) {
  px4_msgs_msg_dds__VehicleCommand_ m{};
  m.timestamp = 0;
  m.param1 = c.param1;
  m.param2 = c.param2;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  m.param3 = nan;
  m.param4 = nan;
  m.param5 = std::numeric_limits<double>::quiet_NaN();
  m.param6 = std::numeric_limits<double>::quiet_NaN();
  m.param7 = nan;
  m.command = c.command;
  m.target_system = static_cast<std::uint8_t>(target_system_);
  m.target_component = 1;
  m.source_system = 1;
  m.source_component = 1;
  m.confirmation = 0;
  m.from_external = true;
  return command_writer_.write(&m) == DDS_RETCODE_OK;
}

Px4Inputs Px4Link::poll(double received_s) {
  Px4Inputs in;
  odometry_reader_.takeEach<px4_msgs_msg_dds__VehicleOdometry_>(
      [&](const px4_msgs_msg_dds__VehicleOdometry_& m, const dds_sample_info_t&) {
        in.odometry.push_back(decodeOdometry(m, received_s));
        in.odometry_timestamp_us = m.timestamp;
      });
  status_reader_.takeEach<px4_msgs_msg_dds__VehicleStatus_>(
      [&](const px4_msgs_msg_dds__VehicleStatus_& m, const dds_sample_info_t&) {
        in.status.push_back(decodeStatus(m));
      });
  ack_reader_.takeEach<px4_msgs_msg_dds__VehicleCommandAck_>(
      [&](const px4_msgs_msg_dds__VehicleCommandAck_& m, const dds_sample_info_t&) {
        in.acks.push_back(decodeAck(m));
      });
  return in;
}

std::size_t Px4Link::matchedPx4() const {
  return odometry_reader_.matchedWriters() + setpoint_writer_.matchedReaders();
}

}  // namespace swarmplan::dds
