// Interface for anything that answers "how far is the nearest obstacle, and which way".
// The optimizer and the front end depend only on this, so they can be tested with analytic fields.
#pragma once

#include "swarmplan/common/types.h"

namespace swarmplan::map {

class DistanceField {
 public:
  virtual ~DistanceField() = default;
  /// Signed distance to the nearest obstacle surface in metres (negative inside).
  [[nodiscard]] virtual double distance(const Vec3& p) const = 0;
  /// Signed distance and its gradient with respect to p (grad must not be null).
  virtual double distanceAndGradient(const Vec3& p, Vec3* grad) const = 0;
};

}  // namespace swarmplan::map
