// Uniform grids over the horizontal plane (x, y), the spatial index of the swarm at scale
// (docs/design.md, "10 to 1000 drones"): which drones are near a point, which obstacles are near
// a point. Both answer a superset (every item whose cell range meets the query's), never fewer:
// the caller computes the exact test on what is returned, so a query through a grid gives the
// same result as the same test over every item.
//
// - PointGrid: points (drone positions), rebuilt whenever they move (sort by cell, O(n log n));
//   a query visits the cells of a box and returns the ids in ascending order.
// - BoxGrid: static boxes (obstacles) in a dense cell array (CSR) over their extent; a box is in
//   every cell it overlaps and a query returns each id once.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "swarmplan/common/check.h"
#include "swarmplan/common/types.h"

namespace swarmplan {

class PointGrid {
 public:
  explicit PointGrid(double cell_m = 1.0) : cell_m_(cell_m) {
    SP_CHECK(cell_m > 0.0 && std::isfinite(cell_m), "grid cell {} m must be > 0", cell_m);
  }
  [[nodiscard]] double cellM() const { return cell_m_; }
  /// Changes the cell size (takes effect at the next build()).
  void setCellM(double cell_m) {
    SP_CHECK(cell_m > 0.0 && std::isfinite(cell_m), "grid cell {} m must be > 0", cell_m);
    cell_m_ = cell_m;
  }

  /// Replaces the points (id = index in `points`).
  void build(std::span<const Vec3> points) {
    entries_.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      entries_[i] = {key(cellOf(points[i].x()), cellOf(points[i].y())), static_cast<int>(i)};
    }
    std::sort(entries_.begin(), entries_.end());
  }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }

  /// Calls f(id) for every point whose cell meets the box [lo, hi] (x, y), ascending by cell then
  /// id; the caller tests the exact distance.
  template <class F>
  void query(const Vec3& lo, const Vec3& hi, F&& f) const {
    const std::int64_t x0 = cellOf(lo.x()), x1 = cellOf(hi.x());
    const std::int64_t y0 = cellOf(lo.y()), y1 = cellOf(hi.y());
    for (std::int64_t cx = x0; cx <= x1; ++cx) {
      // One cell row: keys (cx, y0) .. (cx, y1) are contiguous in the sort order.
      auto it = std::lower_bound(entries_.begin(), entries_.end(),
                                 std::pair<std::int64_t, int>{key(cx, y0), -1});
      const std::int64_t last = key(cx, y1);
      for (; it != entries_.end() && it->first <= last; ++it) f(it->second);
    }
  }
  /// query() over the square of half-width r around p.
  template <class F>
  void queryRadius(const Vec3& p, double r, F&& f) const {
    query(p - Vec3(r, r, 0.0), p + Vec3(r, r, 0.0), std::forward<F>(f));
  }

 private:
  static constexpr std::int64_t kSpan = std::int64_t{1} << 31;
  [[nodiscard]] std::int64_t cellOf(double v) const {
    const double c = std::floor(v / cell_m_);
    return static_cast<std::int64_t>(std::clamp(c, -1e9, 1e9));
  }
  static std::int64_t key(std::int64_t cx, std::int64_t cy) { return cx * kSpan + cy; }

  double cell_m_;
  std::vector<std::pair<std::int64_t, int>> entries_;  // (cell key, id), sorted
};

class BoxGrid {
 public:
  struct Box {
    Vec3 lo;
    Vec3 hi;
  };
  BoxGrid() = default;
  /// Indexes `boxes` (id = index) in cells of cell_m over their joint extent.
  BoxGrid(std::span<const Box> boxes, double cell_m) : cell_m_(cell_m) {
    SP_CHECK(cell_m > 0.0 && std::isfinite(cell_m), "grid cell {} m must be > 0", cell_m);
    if (boxes.empty()) return;
    Vec3 lo = boxes[0].lo, hi = boxes[0].hi;
    for (const Box& b : boxes) {
      lo = lo.cwiseMin(b.lo);
      hi = hi.cwiseMax(b.hi);
    }
    x0_ = lo.x();
    y0_ = lo.y();
    nx_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil((hi.x() - x0_) / cell_m)) + 1);
    ny_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil((hi.y() - y0_) / cell_m)) + 1);
    SP_CHECK(nx_ * ny_ <= (std::int64_t{1} << 26), "box grid of {} x {} cells is too large", nx_,
             ny_);
    std::vector<std::uint32_t> count(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
    const auto forCells = [&](const Box& b, auto&& g) {
      const auto [cx0, cx1] = range(b.lo.x(), b.hi.x(), x0_, nx_);
      const auto [cy0, cy1] = range(b.lo.y(), b.hi.y(), y0_, ny_);
      for (std::int64_t cx = cx0; cx <= cx1; ++cx) {
        for (std::int64_t cy = cy0; cy <= cy1; ++cy) g(static_cast<std::size_t>(cx * ny_ + cy));
      }
    };
    for (const Box& b : boxes) forCells(b, [&](std::size_t c) { ++count[c + 1]; });
    for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
    start_ = count;
    ids_.resize(count.back());
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      forCells(boxes[i], [&](std::size_t c) { ids_[count[c]++] = static_cast<int>(i); });
    }
    seen_.assign(boxes.size(), 0);
  }
  [[nodiscard]] bool empty() const { return seen_.empty(); }
  [[nodiscard]] double cellM() const { return cell_m_; }

  /// Calls f(id) once for every box in a cell that meets [lo, hi] (x, y). Not thread-safe (a
  /// per-query mark); use one BoxGrid per thread or the const overload with your own marks.
  template <class F>
  void query(const Vec3& lo, const Vec3& hi, F&& f) {
    ++stamp_;
    if (stamp_ == 0) {
      std::fill(seen_.begin(), seen_.end(), 0);
      stamp_ = 1;
    }
    visit(lo, hi, [&](int id) {
      if (seen_[static_cast<std::size_t>(id)] == stamp_) return;
      seen_[static_cast<std::size_t>(id)] = stamp_;
      f(id);
    });
  }
  /// Calls f(id) for every (cell, box) pair met: a box spanning several cells may come more than
  /// once. Const and thread-safe.
  template <class F>
  void visit(const Vec3& lo, const Vec3& hi, F&& f) const {
    if (seen_.empty()) return;
    const auto [cx0, cx1] = range(lo.x(), hi.x(), x0_, nx_);
    const auto [cy0, cy1] = range(lo.y(), hi.y(), y0_, ny_);
    for (std::int64_t cx = cx0; cx <= cx1; ++cx) {
      for (std::int64_t cy = cy0; cy <= cy1; ++cy) {
        const auto c = static_cast<std::size_t>(cx * ny_ + cy);
        for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) f(ids_[k]);
      }
    }
  }
  /// Whether the box [lo, hi] reaches outside the indexed extent (then a query is not complete
  /// for whatever lies beyond it: there is nothing there).
  [[nodiscard]] bool coversAll(const Vec3& lo, const Vec3& hi) const {
    return lo.x() <= x0_ && lo.y() <= y0_ && hi.x() >= x0_ + static_cast<double>(nx_) * cell_m_ &&
           hi.y() >= y0_ + static_cast<double>(ny_) * cell_m_;
  }

 private:
  [[nodiscard]] std::pair<std::int64_t, std::int64_t> range(double a, double b, double origin,
                                                            std::int64_t n) const {
    const double lo = std::floor((a - origin) / cell_m_), hi = std::floor((b - origin) / cell_m_);
    const auto clampCell = [&](double c) {
      return static_cast<std::int64_t>(std::clamp(c, 0.0, static_cast<double>(n - 1)));
    };
    return {clampCell(lo), clampCell(hi)};
  }

  double cell_m_ = 1.0;
  double x0_ = 0.0, y0_ = 0.0;
  std::int64_t nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_;
  std::vector<int> ids_;
  std::vector<std::uint32_t> seen_;
  std::uint32_t stamp_ = 0;
};

}  // namespace swarmplan
