#include "swarmplan/swarm/delay_mode.h"

namespace swarmplan::swarm {

std::string toString(DelayMode mode) { return std::string(enumName(mode)); }
std::string toString(DelayCheckRule rule) { return std::string(enumName(rule)); }
std::string toString(DangerSet set) { return std::string(enumName(set)); }

}  // namespace swarmplan::swarm
