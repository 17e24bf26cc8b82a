#include "swarmplan/dds/drone_state_msg.h"

#include <fmt/format.h>

#include <cmath>

namespace swarmplan::dds {

std::optional<std::string> DroneStateMsg::validate() const {
  if (!std::isfinite(stamp_s)) return fmt::format("stamp {} is not finite", stamp_s);
  if (!position_m.allFinite()) return std::string("position is not finite");
  if (!velocity_mps.allFinite()) return std::string("velocity is not finite");
  return std::nullopt;
}

}  // namespace swarmplan::dds
