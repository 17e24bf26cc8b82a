// map.json: {"bounds":{"min":[..],"max":[..]},"resolution":r,"obstacles":[{"type":"box",...}]}
#pragma once

#include <nlohmann/json.hpp>

#include "swarmplan/map/obstacles.h"

namespace swarmplan::map {

nlohmann::json toJson(const WorldMap& world);
/// Parses map.json; throws std::runtime_error naming the offending field.
WorldMap worldFromJson(const nlohmann::json& j);

}  // namespace swarmplan::map
