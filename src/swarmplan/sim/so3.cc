#include "swarmplan/sim/so3.h"

#include <Eigen/SVD>
#include <cmath>

#include "swarmplan/common/check.h"

namespace swarmplan::sim {

double orthonormalityError(const Mat3& r) {
  return (r.transpose() * r - Mat3::Identity()).cwiseAbs().maxCoeff();
}

Mat3 orthonormalize(const Mat3& m) {
  SP_CHECK(m.allFinite(), "rotation matrix has non-finite entries (column-major): [{}]",
           fmt::join(m.data(), m.data() + 9, ", "));
  constexpr double kBjorckRadius =
      0.1;  // Bjorck converges for ||I - X^T X|| < 1; stay well inside.
  constexpr double kTolerance = 1e-15;
  constexpr int kMaxIterations = 6;
  double err = orthonormalityError(m);
  if (err < kBjorckRadius && m.determinant() > 0.0) {
    Mat3 x = m;
    for (int i = 0; i < kMaxIterations && err > kTolerance; ++i) {
      x = 0.5 * x * (3.0 * Mat3::Identity() - x.transpose() * x);
      err = orthonormalityError(x);
    }
    return x;
  }
  const Eigen::JacobiSVD<Mat3> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 u = svd.matrixU();
  const Mat3& v = svd.matrixV();
  if ((u * v.transpose()).determinant() < 0.0) u.col(2) = -u.col(2);  // reflection -> rotation
  return u * v.transpose();
}

}  // namespace swarmplan::sim
