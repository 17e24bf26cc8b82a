// Small SO(3) helpers shared by the dynamics and the controller: the hat map (R^3 -> so(3)),
// its inverse (vee), and projection of a nearly-orthonormal matrix back onto SO(3).
#pragma once

#include <Eigen/Dense>

#include "swarmplan/common/types.h"

namespace swarmplan::sim {

/// x^ : the skew-symmetric matrix with hat(x) * y == x.cross(y).
[[nodiscard]] inline Mat3 hat(const Vec3& x) {
  Mat3 m;
  m << 0.0, -x.z(), x.y(),  //
      x.z(), 0.0, -x.x(),   //
      -x.y(), x.x(), 0.0;
  return m;
}

/// (S)^v : inverse of hat for a skew-symmetric S (the symmetric part is ignored).
[[nodiscard]] inline Vec3 vee(const Mat3& s) {
  return Vec3(0.5 * (s(2, 1) - s(1, 2)), 0.5 * (s(0, 2) - s(2, 0)), 0.5 * (s(1, 0) - s(0, 1)));
}

/// Nearest rotation matrix (polar factor) to `m`. Nearly orthonormal input (the usual case after
/// one integrator step) is refined by Bjorck iterations X <- X (3I - X^T X) / 2; anything farther
/// away goes through an SVD. Throws UsageError for non-finite input.
[[nodiscard]] Mat3 orthonormalize(const Mat3& m);

/// max |(R^T R - I)_ij|: 0 for an exact rotation.
[[nodiscard]] double orthonormalityError(const Mat3& r);

}  // namespace swarmplan::sim
