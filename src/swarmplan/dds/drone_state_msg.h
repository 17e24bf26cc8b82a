// The flown state one drone process broadcasts (DroneState_ on rt/swarmplan/state) for monitors,
// the launcher and logs; planning itself uses trajectories only.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "swarmplan/common/types.h"

namespace swarmplan::dds {

struct DroneStateMsg {
  /// Values of DroneState_::status (msg/DroneState.msg STATUS_*).
  enum class Status : std::uint8_t { kIdle = 0, kFlying = 1, kDone = 2, kStopped = 3 };

  int agent_id = -1;
  /// Sender time of the state, seconds.
  double stamp_s = 0.0;
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
  Status status = Status::kIdle;

  /// nullopt when every number is finite, else a readable reason.
  [[nodiscard]] std::optional<std::string> validate() const;

  bool operator==(const DroneStateMsg& other) const = default;
};

}  // namespace swarmplan::dds
