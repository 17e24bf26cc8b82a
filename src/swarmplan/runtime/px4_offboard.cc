#include "swarmplan/runtime/px4_offboard.h"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

namespace swarmplan::runtime {

namespace px4 {
std::string resultName(std::uint8_t result) {
  switch (result) {
    case 0:
      return "accepted";
    case 1:
      return "temporarily rejected";
    case 2:
      return "denied";
    case 3:
      return "unsupported";
    case 4:
      return "failed";
    case 5:
      return "in progress";
    case 6:
      return "cancelled";
    default:
      return fmt::format("result {}", result);
  }
}
std::string commandName(std::uint32_t command) {
  switch (command) {
    case kCmdNavLand:
      return "NAV_LAND";
    case kCmdDoSetMode:
      return "DO_SET_MODE offboard";
    case kCmdArmDisarm:
      return "ARM";
    default:
      return fmt::format("command {}", command);
  }
}
}  // namespace px4

const char* toString(Px4Phase p) {
  switch (p) {
    case Px4Phase::kConnecting:
      return "connecting";
    case Px4Phase::kStreaming:
      return "streaming";
    case Px4Phase::kOffboard:
      return "offboard";
    case Px4Phase::kArming:
      return "arming";
    case Px4Phase::kClimbing:
      return "climbing";
    case Px4Phase::kTracking:
      return "tracking";
    case Px4Phase::kLanding:
      return "landing";
    case Px4Phase::kLanded:
      return "landed";
    case Px4Phase::kFailed:
      return "failed";
  }
  return "?";
}

Px4Sequence::Px4Sequence(Px4SequenceOptions options, const Vec3& start_ned, double t0_s)
    : o_(options), start_ned_(start_ned), phase_since_s_(t0_s) {}

void Px4Sequence::onOdometry(const Px4Odometry& o) { odometry_ = o; }

void Px4Sequence::onStatus(const Px4Status& s, double now_s) {
  const bool was_armed = armed_;
  status_ = s;
  armed_ = s.arming_state == px4::kArmingStateArmed;
  if (phase_ != Px4Phase::kClimbing && phase_ != Px4Phase::kTracking) return;
  if (s.failsafe) {
    failsafe_active_ = true;
    fail(now_s,
         fmt::format("PX4 failsafe in vehicle_status (nav_state {}): PX4 flies the vehicle now",
                     s.nav_state));
  } else if (was_armed && !armed_) {
    failsafe_active_ = true;
    fail(now_s, "PX4 disarmed the vehicle in flight");
  } else if (s.nav_state != px4::kNavStateOffboard) {
    failsafe_active_ = true;  // someone (or PX4) chose another mode: theirs to fly
    fail(now_s, fmt::format("PX4 left offboard mode (nav_state {})", s.nav_state));
  }
}

void Px4Sequence::onAck(const Px4Ack& a, double now_s) {
  if (!pending_ || a.command != pending_->command || acked_result_) return;
  if (a.result == px4::kResultAccepted) {
    acked_result_ = a.result;
    ack_rtts_s_.push_back(now_s - sent_s_);
  } else if (a.result == px4::kResultTemporarilyRejected) {
    last_result_ = a.result;
    sent_s_ = std::min(sent_s_, now_s - o_.ack_timeout_s + 0.5);  // again in 0.5 s
  } else if (a.result != px4::kResultInProgress) {
    const std::string what = px4::commandName(a.command);
    std::string why = px4::resultName(a.result);
    if (a.command == px4::kCmdArmDisarm) {
      why += status_ && !status_->pre_flight_checks_pass
                 ? "; PX4's preflight checks fail (its log says which)"
                 : "";
      pending_.reset();
      fail(now_s, fmt::format("arming refused by PX4: {}", why));
    } else {
      pending_.reset();
      fail(now_s, fmt::format("PX4 rejected {}: {}", what, why));
    }
  }
}

void Px4Sequence::expectCommand(const Px4Command& c, double /*now_s*/) {
  pending_ = c;
  attempts_ = 0;
  sent_s_ = -1e9;
  acked_result_.reset();
  last_result_.reset();
}

void Px4Sequence::sendPending(double now_s, std::vector<Px4Command>* out) {
  if (!pending_ || acked_result_ || now_s - sent_s_ < o_.ack_timeout_s) return;
  if (attempts_ >= o_.command_attempts) {
    const Px4Command c = *pending_;
    pending_.reset();
    const std::string last =
        last_result_ ? px4::resultName(*last_result_) : std::string("no acknowledgement");
    if (c.command == px4::kCmdArmDisarm) {
      fail(now_s, fmt::format("arming refused by PX4: {} after {} attempts{}", last, attempts_,
                              status_ && !status_->pre_flight_checks_pass
                                  ? "; PX4's preflight checks fail (its log says which)"
                                  : ""));
    } else if (phase_ != Px4Phase::kFailed) {
      fail(now_s, fmt::format("PX4 did not accept {}: {} after {} attempts",
                              px4::commandName(c.command), last, attempts_));
    }
    return;
  }
  out->push_back(*pending_);
  ++attempts_;
  sent_s_ = now_s;
}

void Px4Sequence::enter(Px4Phase p, double now_s) {
  phase_ = p;
  phase_since_s_ = now_s;
}

void Px4Sequence::fail(double now_s, std::string what) {
  if (phase_ == Px4Phase::kFailed) return;
  const bool airborne = armed_ && phase_ != Px4Phase::kConnecting;
  error_ = std::move(what);
  enter(Px4Phase::kFailed, now_s);
  pending_.reset();
  if (airborne && !failsafe_active_) expectCommand({px4::kCmdNavLand, 0.0F, 0.0F}, now_s);
}

bool Px4Sequence::streaming() const {
  return phase_ == Px4Phase::kStreaming || phase_ == Px4Phase::kOffboard ||
         phase_ == Px4Phase::kArming || phase_ == Px4Phase::kClimbing ||
         phase_ == Px4Phase::kTracking;
}

bool Px4Sequence::finished() const {
  return phase_ == Px4Phase::kLanded || (phase_ == Px4Phase::kFailed && !armed_);
}

Vec3 Px4Sequence::climbSetpointNed(double now_s) const {
  if (phase_ != Px4Phase::kClimbing) return ground_ned_;
  const double climbed = o_.climb_rate_mps * std::max(0.0, now_s - climb_from_s_);
  Vec3 sp = start_ned_;
  sp.z() = std::max(start_ned_.z(), ground_ned_.z() - climbed);  // NED: up is -z
  return sp;
}

void Px4Sequence::land(double now_s) {
  if (phase_ == Px4Phase::kFailed) {  // the end of a failed flight: down, whoever flies it
    if (armed_ && !pending_) expectCommand({px4::kCmdNavLand, 0.0F, 0.0F}, now_s);
    return;
  }
  if (phase_ == Px4Phase::kLanding || phase_ == Px4Phase::kLanded) return;
  if (!armed_) {  // never took off
    enter(Px4Phase::kLanded, now_s);
    return;
  }
  enter(Px4Phase::kLanding, now_s);
  expectCommand({px4::kCmdNavLand, 0.0F, 0.0F}, now_s);
}

std::vector<Px4Command> Px4Sequence::step(double now_s) {
  std::vector<Px4Command> out;
  const bool needs_odometry =
      phase_ != Px4Phase::kConnecting && phase_ != Px4Phase::kLanded && phase_ != Px4Phase::kFailed;
  if (needs_odometry && now_s - odometry_->received_s > o_.odometry_timeout_s) {
    fail(now_s, fmt::format("lost PX4's odometry: none for {:.1f} s (in phase {})",
                            now_s - odometry_->received_s, toString(phase_)));
  }
  const double in_phase = now_s - phase_since_s_;
  switch (phase_) {
    case Px4Phase::kConnecting:
      if (odometry_) {
        ground_ned_ = odometry_->position_ned;
        enter(Px4Phase::kStreaming, now_s);
      } else if (in_phase > o_.connect_timeout_s) {
        fail(now_s, fmt::format("PX4 not found: no vehicle_odometry within {:.0f} s", in_phase));
      }
      break;
    case Px4Phase::kStreaming:
      if (in_phase >= o_.stream_before_s) {
        enter(Px4Phase::kOffboard, now_s);
        expectCommand({px4::kCmdDoSetMode, 1.0F, 6.0F}, now_s);
      }
      break;
    case Px4Phase::kOffboard:
      if (acked_result_) {
        pending_.reset();
        enter(Px4Phase::kArming, now_s);
      }
      break;
    case Px4Phase::kArming:
      if (!pending_ &&
          ((status_ && status_->pre_flight_checks_pass) || in_phase >= o_.preflight_wait_s)) {
        expectCommand({px4::kCmdArmDisarm, 1.0F, 0.0F}, now_s);
      } else if (pending_ && acked_result_) {
        pending_.reset();
        armed_ = true;
        climb_from_s_ = now_s;
        ground_ned_ = odometry_->position_ned;
        enter(Px4Phase::kClimbing, now_s);
      }
      break;
    case Px4Phase::kClimbing:
      if ((odometry_->position_ned - start_ned_).norm() <= o_.at_start_tolerance_m &&
          odometry_->velocity_ned.norm() <= o_.at_start_speed_mps) {
        enter(Px4Phase::kTracking, now_s);
      } else if (in_phase > o_.climb_timeout_s) {
        fail(now_s, fmt::format("did not reach the start within {:.0f} s of arming (at {:.2f} m "
                                "from it)",
                                o_.climb_timeout_s, (odometry_->position_ned - start_ned_).norm()));
      }
      break;
    case Px4Phase::kLanding:
      if (acked_result_ && status_ && !armed_) {
        pending_.reset();
        enter(Px4Phase::kLanded, now_s);
      } else if (in_phase > o_.land_timeout_s) {
        fail(now_s, fmt::format("not landed and disarmed {:.0f} s after NAV_LAND", in_phase));
      }
      break;
    case Px4Phase::kTracking:
    case Px4Phase::kLanded:
    case Px4Phase::kFailed:
      break;
  }
  sendPending(now_s, &out);
  return out;
}

}  // namespace swarmplan::runtime
