#include "swarmplan/common/params.h"

#include <fmt/format.h>

namespace swarmplan {

std::string numberText(double v) { return fmt::format("{}", v); }

}  // namespace swarmplan
