#include "swarmplan/viz/chart.h"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "swarmplan/common/check.h"
#include "swarmplan/common/stats.h"
#include "swarmplan/viz/png_file.h"

namespace swarmplan::viz {
namespace {

/// Plot area in pixels and the data range it maps.
struct Frame {
  double left = 80, right = 0, top = 50, bottom = 0;
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  [[nodiscard]] double px(double x) const {
    return left + (x - x_lo) / (x_hi - x_lo) * (right - left);
  }
  [[nodiscard]] double py(double y) const {
    return bottom - (y - y_lo) / (y_hi - y_lo) * (bottom - top);
  }
};

/// A white canvas with its Cairo context; writes the PNG on save().
class Canvas {
 public:
  Canvas(int w, int h)
      : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h)),
        cr_(cairo_create(surface_)) {
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_paint(cr_);
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  }
  ~Canvas() {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  [[nodiscard]] cairo_t* cr() const { return cr_; }
  void save(const std::string& path) const { writePng(surface_, path); }

 private:
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

/// Draws `text` with its anchor at (x, y): ax/ay in [0, 1] select left/centre/right, top/bottom.
void text(cairo_t* cr, const std::string& s, double x, double y, double ax, double ay, double size,
          double angle = 0.0) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, -e.x_bearing - ax * e.width, -e.y_bearing - ay * e.height);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

std::string tickLabel(double v, double step) {
  const int digits = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  return fmt::format("{:.{}f}", std::abs(v) < 1e-12 ? 0.0 : v, digits);
}

void setColor(cairo_t* cr, Rgb c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

/// Title, axis labels, y grid with ticks and the plot frame; x ticks are drawn by the caller.
void drawAxes(cairo_t* cr, const ChartOptions& o, const Frame& f, const std::vector<double>& yt) {
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  text(cr, o.title, o.width_px / 2.0, 16, 0.5, 0.0, 16);
  text(cr, o.x_label, (f.left + f.right) / 2, o.height_px - 12, 0.5, 1.0, 13);
  text(cr, o.y_label, 18, (f.top + f.bottom) / 2, 0.5, 0.0, 13, -std::numbers::pi / 2);
  const double step = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  cairo_set_line_width(cr, 1.0);
  for (double v : yt) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, f.left, f.py(v));
    cairo_line_to(cr, f.right, f.py(v));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, tickLabel(v, step), f.left - 8, f.py(v), 1.0, 0.5, 11);
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 1.5);
  cairo_rectangle(cr, f.left, f.top, f.right - f.left, f.bottom - f.top);
  cairo_stroke(cr);
}

void xTick(cairo_t* cr, const Frame& f, double x, const std::string& label) {
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 1.0);
  cairo_move_to(cr, x, f.bottom);
  cairo_line_to(cr, x, f.bottom + 5);
  cairo_stroke(cr);
  text(cr, label, x, f.bottom + 9, 0.5, 0.0, 11);
}

/// The y range: options, else the data range padded by 5% (from 0 when all data are >= 0).
void fitY(Frame& f, const ChartOptions& o, double lo, double hi) {
  if (!(lo <= hi)) lo = 0, hi = 1;
  if (lo >= 0) lo = 0;
  if (hi - lo < 1e-9) hi = lo + 1.0;
  const double pad = 0.05 * (hi - lo);
  f.y_lo = o.y_min.value_or(lo == 0 ? 0 : lo - pad);
  f.y_hi = o.y_max.value_or(hi + pad);
  const auto ticks = niceTicks(f.y_lo, f.y_hi);
  if (!o.y_min) f.y_lo = std::min(f.y_lo, ticks.front());
  if (!o.y_max) f.y_hi = std::max(f.y_hi, ticks.back());
}

void legend(cairo_t* cr, const Frame& f, const std::vector<std::pair<std::string, Rgb>>& items) {
  if (items.empty()) return;
  cairo_set_font_size(cr, 12);
  double w = 0;
  for (const auto& [label, color] : items) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, label.c_str(), &e);
    w = std::max(w, e.x_advance);
  }
  const double x0 = f.right - w - 44, y0 = f.top + 8, row = 18;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, x0, y0, w + 36, row * static_cast<double>(items.size()) + 6);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const double y = y0 + 3 + row * (static_cast<double>(i) + 0.5);
    setColor(cr, items[i].second);
    cairo_set_line_width(cr, 3.0);
    cairo_move_to(cr, x0 + 6, y);
    cairo_line_to(cr, x0 + 24, y);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, items[i].first, x0 + 30, y, 0.0, 0.5, 12);
  }
}

Frame frameFor(const ChartOptions& o) {
  SP_CHECK(o.width_px >= 200 && o.height_px >= 150, "chart size {} x {} px", o.width_px,
           o.height_px);
  Frame f;
  f.right = o.width_px - 20.0;
  f.bottom = o.height_px - 50.0;
  return f;
}

}  // namespace

std::vector<double> niceTicks(double lo, double hi, int target) {
  SP_CHECK(std::isfinite(lo) && std::isfinite(hi) && hi > lo && target >= 2, "range [{}, {}]", lo,
           hi);
  const double raw = (hi - lo) / (target - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  std::vector<double> t;
  for (double v = std::floor(lo / step + 1e-9) * step; v <= hi + step * (1 - 1e-9); v += step) {
    t.push_back(v);
    if (v >= hi - 1e-9 * step) break;
  }
  return t;
}

Box boxOf(const std::string& label, const std::string& group, Rgb color,
          const std::vector<double>& v) {
  Box b;
  b.label = label;
  b.group = group;
  b.color = color;
  b.n = static_cast<int>(v.size());
  if (v.empty()) return b;
  b.min = *std::min_element(v.begin(), v.end());
  b.max = *std::max_element(v.begin(), v.end());
  b.q1 = quantile(v, 0.25);
  b.median = quantile(v, 0.5);
  b.q3 = quantile(v, 0.75);
  return b;
}

void saveLineChart(const std::string& png_path, const ChartOptions& o,
                   const std::vector<Series>& series) {
  Frame f = frameFor(o);
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (const auto& s : series) {
    SP_CHECK(s.x.size() == s.y.size(), "series '{}': {} x values, {} y values", s.label, s.x.size(),
             s.y.size());
    SP_CHECK(s.lo.empty() || (s.lo.size() == s.y.size() && s.hi.size() == s.y.size()),
             "series '{}': error bars must match the points", s.label);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      xlo = std::min(xlo, s.x[i]);
      xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.lo.empty() ? s.y[i] : s.lo[i]);
      yhi = std::max(yhi, s.hi.empty() ? s.y[i] : s.hi[i]);
    }
  }
  if (!(xlo <= xhi)) xlo = 0, xhi = 1;
  const double xpad = xhi > xlo ? 0.05 * (xhi - xlo) : 1.0;
  f.x_lo = xlo - xpad;
  f.x_hi = xhi + xpad;
  fitY(f, o, ylo, yhi);
  Canvas canvas(o.width_px, o.height_px);
  cairo_t* cr = canvas.cr();
  drawAxes(cr, o, f, niceTicks(f.y_lo, f.y_hi));
  const auto xt = niceTicks(xlo, xhi > xlo ? xhi : xlo + 1);
  for (double x : xt) {
    if (x >= f.x_lo && x <= f.x_hi)
      xTick(cr, f, f.px(x), tickLabel(x, xt.size() > 1 ? xt[1] - xt[0] : 1));
  }
  std::vector<std::pair<std::string, Rgb>> items;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    // Error bars slightly offset per series so overlapping intervals stay visible.
    const double dx = (static_cast<double>(k) - (series.size() - 1) / 2.0) * 4.0;
    setColor(cr, s.color);
    cairo_set_line_width(cr, 2.0);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double x = f.px(s.x[i]) + dx, y = f.py(s.y[i]);
      if (i == 0)
        cairo_move_to(cr, x, y);
      else
        cairo_line_to(cr, x, y);
    }
    cairo_stroke(cr);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double x = f.px(s.x[i]) + dx;
      if (!s.lo.empty()) {
        cairo_set_line_width(cr, 1.2);
        cairo_move_to(cr, x, f.py(s.lo[i]));
        cairo_line_to(cr, x, f.py(s.hi[i]));
        for (double yy : {s.lo[i], s.hi[i]}) {
          cairo_move_to(cr, x - 4, f.py(yy));
          cairo_line_to(cr, x + 4, f.py(yy));
        }
        cairo_stroke(cr);
      }
      cairo_arc(cr, x, f.py(s.y[i]), 4.0, 0, 2 * std::numbers::pi);
      cairo_fill(cr);
    }
    items.emplace_back(s.label, s.color);
  }
  legend(cr, f, items);
  canvas.save(png_path);
}

void saveBoxPlot(const std::string& png_path, const ChartOptions& o,
                 const std::vector<Box>& boxes) {
  Frame f = frameFor(o);
  double ylo = std::numeric_limits<double>::infinity(), yhi = -ylo;
  for (const auto& b : boxes) {
    ylo = std::min(ylo, b.min);
    yhi = std::max(yhi, b.max);
  }
  f.x_lo = 0;
  f.x_hi = std::max<double>(1.0, static_cast<double>(boxes.size()));
  fitY(f, o, ylo, yhi);
  Canvas canvas(o.width_px, o.height_px);
  cairo_t* cr = canvas.cr();
  drawAxes(cr, o, f, niceTicks(f.y_lo, f.y_hi));
  const double slot = (f.right - f.left) / f.x_hi;
  const double half = std::min(40.0, slot * 0.3);
  std::vector<std::pair<std::string, Rgb>> items;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    const double cx = f.left + slot * (static_cast<double>(i) + 0.5);
    xTick(cr, f, cx, b.label);
    if (b.n == 0) continue;
    cairo_set_source_rgba(cr, b.color.r, b.color.g, b.color.b, 0.35);
    cairo_rectangle(cr, cx - half, f.py(b.q3), 2 * half, f.py(b.q1) - f.py(b.q3));
    cairo_fill(cr);
    setColor(cr, b.color);
    cairo_set_line_width(cr, 1.5);
    cairo_rectangle(cr, cx - half, f.py(b.q3), 2 * half, f.py(b.q1) - f.py(b.q3));
    cairo_move_to(cr, cx, f.py(b.q3));
    cairo_line_to(cr, cx, f.py(b.max));
    cairo_move_to(cr, cx, f.py(b.q1));
    cairo_line_to(cr, cx, f.py(b.min));
    for (double v : {b.min, b.max}) {
      cairo_move_to(cr, cx - half / 2, f.py(v));
      cairo_line_to(cr, cx + half / 2, f.py(v));
    }
    cairo_stroke(cr);
    cairo_set_line_width(cr, 3.0);
    cairo_move_to(cr, cx - half, f.py(b.median));
    cairo_line_to(cr, cx + half, f.py(b.median));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    text(cr, fmt::format("n={}", b.n), cx, f.py(b.max) - 4, 0.5, 1.0, 10);
    const std::string& key = b.group.empty() ? b.label : b.group;
    const bool seen =
        std::any_of(items.begin(), items.end(), [&](const auto& it) { return it.first == key; });
    if (!seen) items.emplace_back(key, b.color);
  }
  legend(cr, f, items);
  canvas.save(png_path);
}

}  // namespace swarmplan::viz
