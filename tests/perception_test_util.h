// Small builders shared by the perception tests.
#pragma once

#include "swarmplan/common/types.h"
#include "swarmplan/map/obstacles.h"

namespace swarmplan::perception::test {

inline map::Bounds bounds(const Vec3& lo, const Vec3& hi) { return map::Bounds{lo, hi}; }
inline map::Box box(const Vec3& lo, const Vec3& hi) { return map::Box{lo, hi}; }

}  // namespace swarmplan::perception::test
