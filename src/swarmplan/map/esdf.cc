#include "swarmplan/map/esdf.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "swarmplan/common/check.h"

namespace swarmplan::map {
namespace {

// Squared voxel distance standing for "no such voxel in the line/box". Large enough to lose
// against any real squared distance, small enough that sums stay finite; its square root
// (1e5 voxels) is what a grid without obstacles reports.
constexpr float kFar = 1e10f;
// Row distance standing for "none in this row" before squaring.
constexpr float kNoneLinear = 1e9f;

// Felzenszwalb-Huttenlocher lower envelope of parabolas: d[q] = min_p (q - p)^2 + f(p) for the
// n values read from data[0], data[stride], ... and written back in place. f holds doubles, v/z
// are scratch of size n and n + 1.
void envelope1d(float* data, std::ptrdiff_t stride, int n, double* f, int* v, double* z) {
  bool constant = true;
  for (int q = 0; q < n; ++q) {
    f[q] = data[q * stride];
    constant = constant && f[q] == f[0];
  }
  // A constant line is its own envelope (every voxel is its own minimiser). Common: free columns
  // of the distance-to-free field, columns through full-height obstacles along z.
  if (constant) return;
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    const double fq = f[q] + static_cast<double>(q) * q;
    double s;
    // z[0] = -inf stops the loop at k = 0.
    while (true) {
      const int p = v[k];
      s = (fq - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double d = q - v[k];
    data[q * stride] = static_cast<float>(d * d + f[v[k]]);
  }
}

}  // namespace

Esdf::Esdf(OccupancyGrid grid) : grid_(std::move(grid)) {
  const std::size_t n = grid_.voxelCount();
  dist_m_.assign(n, 0.0f);
  sq_to_occupied_.assign(n, 0.0f);
  sq_to_free_.assign(n, 0.0f);
  const int longest = grid_.size().maxCoeff();
  line_f_.assign(longest, 0.0);
  line_z_.assign(longest + 1, 0.0);
  line_v_.assign(longest, 0);
  rebuild();
}

void Esdf::rebuild() { computeBox(Vec3i::Zero(), grid_.size() - Vec3i::Ones()); }

void Esdf::updateBox(const Vec3i& lo, const Vec3i& hi, int margin_voxels) {
  SP_CHECK(margin_voxels >= 0, "margin {} voxels must be >= 0", margin_voxels);
  SP_CHECK((lo.array() <= hi.array()).all(), "empty box lo ({}, {}, {}) hi ({}, {}, {})", lo.x(),
           lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
  const Vec3i glo = (lo.array() - margin_voxels).max(0);
  const Vec3i ghi = (hi.array() + margin_voxels).min(grid_.size().array() - 1);
  if ((glo.array() > ghi.array()).any()) return;  // box entirely outside the grid
  computeBox(glo, ghi);
}

void Esdf::computeBox(const Vec3i& lo, const Vec3i& hi) {
  const int nx = grid_.size().x();
  const std::ptrdiff_t sy = nx;
  const std::ptrdiff_t sz = static_cast<std::ptrdiff_t>(nx) * grid_.size().y();
  const std::uint8_t* occ = grid_.data().data();
  float* to_occ = sq_to_occupied_.data();
  float* to_free = sq_to_free_.data();

  // Pass x: exact 1-D distances along each row with two sweeps (binary input needs no envelope).
  const int len_x = hi.x() - lo.x() + 1;
  for (int k = lo.z(); k <= hi.z(); ++k) {
    for (int j = lo.y(); j <= hi.y(); ++j) {
      const std::ptrdiff_t row = lo.x() + j * sy + k * sz;
      const std::uint8_t* o = occ + row;
      float* a = to_occ + row;
      float* b = to_free + row;
      // Forward: distance (voxels) to the last occupied / free voxel at or before i; then
      // backward with the next one at or after i, and square.
      int last_occ = -1, last_free = -1;
      for (int i = 0; i < len_x; ++i) {
        if (o[i] != 0) {
          last_occ = i;
        } else {
          last_free = i;
        }
        a[i] = last_occ >= 0 ? static_cast<float>(i - last_occ) : kNoneLinear;
        b[i] = last_free >= 0 ? static_cast<float>(i - last_free) : kNoneLinear;
      }
      int next_occ = -1, next_free = -1;
      for (int i = len_x - 1; i >= 0; --i) {
        if (o[i] != 0) {
          next_occ = i;
        } else {
          next_free = i;
        }
        float da = a[i], db = b[i];
        if (next_occ >= 0) da = std::min(da, static_cast<float>(next_occ - i));
        if (next_free >= 0) db = std::min(db, static_cast<float>(next_free - i));
        a[i] = da >= kNoneLinear ? kFar : da * da;
        b[i] = db >= kNoneLinear ? kFar : db * db;
      }
    }
  }

  double* f = line_f_.data();
  double* z = line_z_.data();
  int* v = line_v_.data();
  // Pass y, then pass z: lower envelopes on the squared distances.
  const int len_y = hi.y() - lo.y() + 1;
  if (len_y > 1) {
    for (int k = lo.z(); k <= hi.z(); ++k) {
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const std::ptrdiff_t start = i + lo.y() * sy + k * sz;
        envelope1d(to_occ + start, sy, len_y, f, v, z);
        envelope1d(to_free + start, sy, len_y, f, v, z);
      }
    }
  }
  const int len_z = hi.z() - lo.z() + 1;
  if (len_z > 1) {
    for (int j = lo.y(); j <= hi.y(); ++j) {
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const std::ptrdiff_t start = i + j * sy + lo.z() * sz;
        envelope1d(to_occ + start, sz, len_z, f, v, z);
        envelope1d(to_free + start, sz, len_z, f, v, z);
      }
    }
  }

  const float res = static_cast<float>(grid_.resolution());
  for (int k = lo.z(); k <= hi.z(); ++k) {
    for (int j = lo.y(); j <= hi.y(); ++j) {
      const std::ptrdiff_t row = j * sy + k * sz;
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const std::ptrdiff_t l = row + i;
        dist_m_[l] = occ[l] != 0 ? -res * std::sqrt(to_free[l]) : res * std::sqrt(to_occ[l]);
      }
    }
  }
}

double Esdf::voxelDistance(const Vec3i& idx) const {
  SP_CHECK(grid_.inside(idx), "voxel ({}, {}, {}) outside grid {}x{}x{}", idx.x(), idx.y(), idx.z(),
           grid_.size().x(), grid_.size().y(), grid_.size().z());
  return dist_m_[grid_.linear(idx)];
}

double Esdf::distance(const Vec3& p) const {
  Vec3 unused;
  return distanceAndGradient(p, &unused);
}

double Esdf::distanceAndGradient(const Vec3& p, Vec3* grad) const {
  const Vec3i& n = grid_.size();
  const double inv_res = 1.0 / grid_.resolution();
  // Cell of the interpolation lattice (voxel centres) and the fractions inside it.
  int base[3];
  double t[3];
  double scale[3];  // d(fraction)/dp, zero along clamped axes
  std::ptrdiff_t step[3];
  const std::ptrdiff_t strides[3] = {1, n.x(), static_cast<std::ptrdiff_t>(n.x()) * n.y()};
  for (int a = 0; a < 3; ++a) {
    double u = (p[a] - grid_.bounds().min[a]) * inv_res - 0.5;
    scale[a] = inv_res;
    if (!(u > 0.0)) {  // also maps NaN to the first centre
      u = 0.0;
      scale[a] = 0.0;
    } else if (u > n[a] - 1) {
      u = n[a] - 1;
      scale[a] = 0.0;
    }
    if (n[a] == 1) {
      base[a] = 0;
      t[a] = 0.0;
      step[a] = 0;
      scale[a] = 0.0;
      continue;
    }
    base[a] = std::min(static_cast<int>(u), n[a] - 2);
    t[a] = u - base[a];
    step[a] = strides[a];
  }
  const float* c = dist_m_.data() + base[0] + base[1] * strides[1] + base[2] * strides[2];
  const double v000 = c[0], v100 = c[step[0]];
  const double v010 = c[step[1]], v110 = c[step[1] + step[0]];
  const double v001 = c[step[2]], v101 = c[step[2] + step[0]];
  const double v011 = c[step[2] + step[1]], v111 = c[step[2] + step[1] + step[0]];
  const double tx = t[0], ty = t[1], tz = t[2];
  // Along x on the four cell edges, then y, then z.
  const double d00 = v100 - v000, d10 = v110 - v010, d01 = v101 - v001, d11 = v111 - v011;
  const double a00 = v000 + tx * d00, a10 = v010 + tx * d10;
  const double a01 = v001 + tx * d01, a11 = v011 + tx * d11;
  const double b0 = a00 + ty * (a10 - a00), b1 = a01 + ty * (a11 - a01);
  const double value = b0 + tz * (b1 - b0);
  const double ddx = (1.0 - tz) * (d00 + ty * (d10 - d00)) + tz * (d01 + ty * (d11 - d01));
  const double ddy = (1.0 - tz) * (a10 - a00) + tz * (a11 - a01);
  const double ddz = b1 - b0;
  *grad = Vec3(ddx * scale[0], ddy * scale[1], ddz * scale[2]);
  return value;
}

}  // namespace swarmplan::map
