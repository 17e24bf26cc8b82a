// The DDS endpoints of one PX4 vehicle's uXRCE-DDS bridge (docs/px4.md): setpoints and commands
// to rt/<ns>/fmu/in/..., odometry, vehicle status and command acks from rt/<ns>/fmu/out/...
// (ns = "" for instance 0, "px4_N" for instance N; PX4_UXRCE_DDS_NS overrides on PX4's side and
// --px4-namespace here). Types px4_msgs::msg::dds_::<Name>_ generated from PX4's definitions
// (msg/px4/), best-effort volatile QoS as PX4 publishes them. Messages are stamped 0: PX4 stamps
// them on receipt. Decoding into runtime/px4_offboard.h's plain structs is separate, for tests.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarmplan/dds/participant.h"
#include "swarmplan/dds/reader.h"
#include "swarmplan/dds/topic.h"
#include "swarmplan/dds/writer.h"
#include "swarmplan/runtime/px4_frame.h"
#include "swarmplan/runtime/px4_offboard.h"

struct px4_msgs_msg_dds__VehicleOdometry_;
struct px4_msgs_msg_dds__VehicleStatus_;
struct px4_msgs_msg_dds__VehicleCommandAck_;

namespace swarmplan::dds {

/// "rt/fmu/" for instance 0, "rt/px4_N/fmu/" for N > 0; a non-empty `ns` replaces "px4_N".
std::string px4TopicPrefix(int instance, const std::string& ns = "");

/// Decoders of PX4's samples (plain CDR as PX4 sends them, taken by Cyclone).
runtime::Px4Odometry decodeOdometry(const px4_msgs_msg_dds__VehicleOdometry_& m, double received_s);
runtime::Px4Status decodeStatus(const px4_msgs_msg_dds__VehicleStatus_& m);
runtime::Px4Ack decodeAck(const px4_msgs_msg_dds__VehicleCommandAck_& m);

/// What was taken in one poll.
struct Px4Inputs {
  std::vector<runtime::Px4Odometry> odometry;  ///< oldest first
  std::vector<runtime::Px4Status> status;
  std::vector<runtime::Px4Ack> acks;
  std::uint64_t odometry_timestamp_us = 0;  ///< PX4's stamp of the newest odometry (0: none)
};

/// The DDS domain of PX4's uXRCE-DDS bridge (PX4's UXRCE_DDS_DOM_ID) when none is given: the
/// swarm's own without DDS Security; with it the next one (229 for 230). PX4's bridge has no
/// security, and Cyclone DDS 0.10 cannot hold a secured and an unsecured participant in one
/// domain of one process (a participant without security properties is refused once a secured
/// one exists, and creating a topic on one made before crashes), so a secured drone's PX4 link
/// needs a domain of its own.
[[nodiscard]] int defaultPx4Domain(int swarm_domain, bool secured);

/// The DDS participants of one drone: the swarm's (secured or not) and, when the PX4 link is on
/// another domain, one without security there for it (same configuration). Otherwise one
/// participant serves both.
class DroneParticipants {
 public:
  /// px4_domain: the domain of the drone's PX4 bridge, nullopt without PX4. Throws UsageError
  /// for a secured swarm with PX4 on the swarm's own domain, DdsError (UsageError for missing
  /// credential files) as Participant does.
  DroneParticipants(const ParticipantOptions& swarm, std::optional<int> px4_domain);
  [[nodiscard]] const Participant& swarm() const { return swarm_; }
  [[nodiscard]] const Participant& px4() const { return px4_ ? *px4_ : swarm_; }
  /// Whether the PX4 link has a participant (and a domain) of its own.
  [[nodiscard]] bool separate() const { return px4_.has_value(); }

 private:
  Participant swarm_;
  std::optional<Participant> px4_;
};

class Px4Link {
 public:
  /// Throws DdsError on setup failure. target_system: the instance's MAV_SYS_ID (instance + 1).
  Px4Link(const Participant& p, int instance, const std::string& ns = "");

  /// offboard_control_mode (position, velocity and acceleration) and trajectory_setpoint.
  bool sendSetpoint(const runtime::Px4Setpoint& s);
  bool sendCommand(const runtime::Px4Command& c);
  /// Takes every sample received since the last poll; received_s stamps the odometry.
  Px4Inputs poll(double received_s);

  [[nodiscard]] const std::string& prefix() const { return prefix_; }
  /// PX4's endpoints matched so far (0: nobody there).
  [[nodiscard]] std::size_t matchedPx4() const;

 private:
  std::string prefix_;
  int target_system_;
  Topic mode_topic_, setpoint_topic_, command_topic_, odometry_topic_, status_topic_, ack_topic_;
  Writer mode_writer_, setpoint_writer_, command_writer_;
  Reader odometry_reader_, status_reader_, ack_reader_;
};

}  // namespace swarmplan::dds
