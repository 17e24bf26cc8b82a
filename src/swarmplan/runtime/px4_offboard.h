// The offboard sequence of one PX4 vehicle as a clock-free state machine (docs/px4.md), fed with
// what PX4 publishes (odometry, vehicle status, command acks) and the time; it answers with the
// vehicle_command messages to send, and says whether offboard setpoints must be streamed and
// which: a hold at the ground, the climb to the start, or the committed trajectory.
//
//   connecting --odometry--> streaming (setpoints only, stream_before_s)
//   streaming --> offboard: DO_SET_MODE(1, 6), acked --> arming: waits (at most preflight_wait_s)
//     for pre_flight_checks_pass, ARM_DISARM(1), acked --> climbing: the setpoint rises at
//     climb_rate_mps to the start --> at the start, at rest --> tracking (the Agent flies)
//   tracking --land()--> landing: NAV_LAND, acked --> disarmed --> landed
//   any --failure--> failed, with error(): PX4 not found, a command refused or not acked, lost
//     odometry, a failsafe or a mode change seen in vehicle_status. A vehicle in the air is sent
//     NAV_LAND (unless PX4's own failsafe already flies it); one on the ground stays disarmed.
//
// A command that PX4 rejects temporarily (or does not ack within ack_timeout_s) is sent again,
// at most command_attempts times; denied, unsupported or failed is final.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarmplan/common/types.h"

namespace swarmplan::runtime {

/// The values of PX4's messages this needs (msg/px4/*.msg).
namespace px4 {
constexpr std::uint32_t kCmdNavLand = 21;
constexpr std::uint32_t kCmdDoSetMode = 176;
constexpr std::uint32_t kCmdArmDisarm = 400;
constexpr std::uint8_t kResultAccepted = 0;
constexpr std::uint8_t kResultTemporarilyRejected = 1;
constexpr std::uint8_t kResultInProgress = 5;
constexpr std::uint8_t kArmingStateDisarmed = 1;
constexpr std::uint8_t kArmingStateArmed = 2;
constexpr std::uint8_t kNavStateOffboard = 14;
constexpr std::uint8_t kNavStateAutoLand = 18;
/// "accepted", "temporarily rejected", "denied", ... (VehicleCommandAck.msg).
std::string resultName(std::uint8_t result);
std::string commandName(std::uint32_t command);
}  // namespace px4

struct Px4Odometry {
  double received_s = 0.0;
  Vec3 position_ned = Vec3::Zero();
  Vec3 velocity_ned = Vec3::Zero();
};
struct Px4Status {
  std::uint8_t arming_state = 0;
  std::uint8_t nav_state = 0;
  bool failsafe = false;
  bool pre_flight_checks_pass = false;
};
struct Px4Ack {
  std::uint32_t command = 0;
  std::uint8_t result = 0;
};
struct Px4Command {
  std::uint32_t command = 0;
  float param1 = 0.0F;
  float param2 = 0.0F;
};

enum class Px4Phase {
  kConnecting,
  kStreaming,
  kOffboard,
  kArming,
  kClimbing,
  kTracking,
  kLanding,
  kLanded,
  kFailed
};
const char* toString(Px4Phase p);

struct Px4SequenceOptions {
  double connect_timeout_s = 60.0;  ///< no odometry by then: PX4 not found
  double stream_before_s = 1.0;     ///< setpoints streamed before DO_SET_MODE
  double preflight_wait_s = 20.0;   ///< waiting for pre_flight_checks_pass before arming
  double ack_timeout_s = 1.0;       ///< a command not acked by then is sent again
  int command_attempts = 5;         ///< sends of one command before giving up
  double odometry_timeout_s = 0.5;  ///< odometry silence that counts as lost
  double climb_rate_mps = 0.8;      ///< the take-off setpoint rises this fast
  double at_start_tolerance_m = 0.3;
  double at_start_speed_mps = 0.3;
  double climb_timeout_s = 30.0;
  double land_timeout_s = 40.0;
};

class Px4Sequence {
 public:
  /// `start`: the scenario start in the vehicle's local NED frame; ground_ned: where it stands.
  Px4Sequence(Px4SequenceOptions options, const Vec3& start_ned, double t0_s);

  void onOdometry(const Px4Odometry& o);
  /// Moves the start (local NED), e.g. once the first odometry placed the frame.
  void setStart(const Vec3& start_ned) { start_ned_ = start_ned; }
  void onStatus(const Px4Status& s, double now_s);
  void onAck(const Px4Ack& a, double now_s);
  /// Advances to now_s; returns the commands to send now.
  std::vector<Px4Command> step(double now_s);
  /// Ends the flight: NAV_LAND (from any airborne phase, also after a failure), then wait for
  /// disarm.
  void land(double now_s);

  [[nodiscard]] Px4Phase phase() const { return phase_; }
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] bool failed() const { return phase_ == Px4Phase::kFailed; }
  /// Offboard setpoints must be streamed now (streaming .. tracking).
  [[nodiscard]] bool streaming() const;
  /// The take-off setpoint (NED) while streaming .. climbing.
  [[nodiscard]] Vec3 climbSetpointNed(double now_s) const;
  [[nodiscard]] const std::optional<Px4Odometry>& odometry() const { return odometry_; }
  [[nodiscard]] bool armed() const { return armed_; }
  /// Command -> ack round trips (s) of the accepted commands, through the bridge both ways.
  [[nodiscard]] const std::vector<double>& ackRoundTripsS() const { return ack_rtts_s_; }
  /// Where the vehicle stood (its odometry, local NED) when PX4 accepted the arming: the ground
  /// under its start, with the estimator aligned (earlier odometry may still move).
  [[nodiscard]] const Vec3& groundNed() const { return ground_ned_; }
  /// Landing or landed after failing: where it stands (true once disarmed on the ground).
  [[nodiscard]] bool finished() const;

 private:
  void fail(double now_s, std::string what);
  void enter(Px4Phase p, double now_s);
  /// Sends (again) the command of the phase when due; fails after the last attempt.
  void sendPending(double now_s, std::vector<Px4Command>* out);
  void expectCommand(const Px4Command& c, double now_s);

  Px4SequenceOptions o_;
  Vec3 start_ned_;
  Vec3 ground_ned_ = Vec3::Zero();
  Px4Phase phase_ = Px4Phase::kConnecting;
  double phase_since_s_ = 0.0;
  double climb_from_s_ = 0.0;
  std::string error_;
  std::optional<Px4Odometry> odometry_;
  std::optional<Px4Status> status_;
  bool armed_ = false;
  bool failsafe_active_ = false;
  // The command awaiting its ack.
  std::optional<Px4Command> pending_;
  int attempts_ = 0;
  double sent_s_ = -1e9;
  std::optional<std::uint8_t> acked_result_;
  std::optional<std::uint8_t> last_result_;
  std::vector<double> ack_rtts_s_;  // the last non-final answer
};

}  // namespace swarmplan::runtime
