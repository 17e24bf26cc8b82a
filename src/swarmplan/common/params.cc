#include "swarmplan/common/params.h"

#include <fmt/format.h>

#include <cstdlib>

namespace swarmplan {

std::string numberText(double v) {
  for (int digits = 1; digits <= 17; ++digits) {
    const std::string s = fmt::format("{:.{}g}", v, digits);
    if (std::strtod(s.c_str(), nullptr) == v) return s;
  }
  return fmt::format("{:.17g}", v);
}

}  // namespace swarmplan
