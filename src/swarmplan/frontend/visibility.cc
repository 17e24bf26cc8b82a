#include "swarmplan/frontend/visibility.h"

#include "swarmplan/map/raycast.h"

namespace swarmplan::frontend {

bool VisibilityChecker::visible(const Vec3& a, const Vec3& b) const {
  return free(b) && map::lineOfSight(*grid_, a, b);
}

}  // namespace swarmplan::frontend
