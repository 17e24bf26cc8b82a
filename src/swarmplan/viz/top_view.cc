#include "swarmplan/viz/top_view.h"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <variant>

#include "swarmplan/viz/png_file.h"

namespace swarmplan::viz {

Rgb agentColor(int i) {
  static constexpr Rgb kPalette[] = {{0.12, 0.47, 0.71}, {0.84, 0.15, 0.16}, {0.17, 0.63, 0.17},
                                     {1.00, 0.50, 0.05}, {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29},
                                     {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50}, {0.74, 0.74, 0.13},
                                     {0.09, 0.75, 0.81}};
  return kPalette[static_cast<std::size_t>(std::abs(i)) % std::size(kPalette)];
}

namespace {

/// px_per_m, lowered for very large maps so the picture stays within 16000 px a side and 64
/// megapixels (Cairo's limit is 32767 px; 64 Mpx is 256 MB of raster).
double boundedScale(const Vec3& size, double px_per_m) {
  constexpr double kMaxSidePx = 16000.0;
  constexpr double kMaxPixels = 64e6;
  const double sx = std::max(size.x(), 1e-3);
  const double sy = std::max(size.y(), 1e-3);
  return std::min({px_per_m, kMaxSidePx / std::max(sx, sy), std::sqrt(kMaxPixels / (sx * sy))});
}

}  // namespace

TopView::TopView(const map::Bounds& bounds, double px_per_m)
    : bounds_(bounds), scale_(boundedScale(bounds.size(), px_per_m)) {
  const Vec3 size = bounds.size();
  const int w = static_cast<int>(std::ceil(size.x() * scale_ + 2 * margin_px_));
  const int h = static_cast<int>(std::ceil(size.y() * scale_ + 2 * margin_px_));
  surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cr_ = cairo_create(surface_);
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
  cairo_set_source_rgb(cr_, 0.97, 0.97, 0.97);
  cairo_rectangle(cr_, px(bounds.min.x()), py(bounds.max.y()), size.x() * scale_,
                  size.y() * scale_);
  cairo_fill_preserve(cr_);
  cairo_set_source_rgb(cr_, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr_, 1.5);
  cairo_stroke(cr_);
}

TopView::~TopView() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

double TopView::px(double x) const { return margin_px_ + (x - bounds_.min.x()) * scale_; }
double TopView::py(double y) const { return margin_px_ + (bounds_.max.y() - y) * scale_; }

void TopView::drawObstacles(const map::WorldMap& world) {
  cairo_set_source_rgb(cr_, 0.45, 0.45, 0.48);
  for (const auto& o : world.obstacles) {
    if (const auto* b = std::get_if<map::Box>(&o)) {
      cairo_rectangle(cr_, px(b->min.x()), py(b->max.y()), (b->max.x() - b->min.x()) * scale_,
                      (b->max.y() - b->min.y()) * scale_);
    } else if (const auto* c = std::get_if<map::Cylinder>(&o)) {
      cairo_new_sub_path(cr_);
      cairo_arc(cr_, px(c->center.x()), py(c->center.y()), c->radius_m * scale_, 0,
                2 * std::numbers::pi);
    }
    cairo_fill(cr_);
  }
}

void TopView::drawPath(const Path& path, Rgb color, double width_px, double alpha) {
  if (path.size() < 2) return;
  cairo_set_source_rgba(cr_, color.r, color.g, color.b, alpha);
  cairo_set_line_width(cr_, width_px);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  cairo_move_to(cr_, px(path[0].x()), py(path[0].y()));
  for (std::size_t i = 1; i < path.size(); ++i)
    cairo_line_to(cr_, px(path[i].x()), py(path[i].y()));
  cairo_stroke(cr_);
}

void TopView::drawCircle(const Vec3& center, double radius_m, Rgb color, double alpha) {
  cairo_set_source_rgba(cr_, color.r, color.g, color.b, alpha);
  cairo_new_sub_path(cr_);
  cairo_arc(cr_, px(center.x()), py(center.y()), radius_m * scale_, 0, 2 * std::numbers::pi);
  cairo_fill(cr_);
}

void TopView::drawStart(const Vec3& p, Rgb color, const std::string& label) {
  cairo_set_source_rgb(cr_, color.r, color.g, color.b);
  cairo_new_sub_path(cr_);
  cairo_arc(cr_, px(p.x()), py(p.y()), 6, 0, 2 * std::numbers::pi);
  cairo_fill(cr_);
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr_, 13);
  cairo_move_to(cr_, px(p.x()) + 8, py(p.y()) - 8);
  cairo_show_text(cr_, label.c_str());
}

void TopView::drawGoal(const Vec3& p, Rgb color) {
  cairo_set_source_rgb(cr_, color.r, color.g, color.b);
  cairo_set_line_width(cr_, 3);
  const double x = px(p.x()), y = py(p.y());
  cairo_move_to(cr_, x - 6, y - 6);
  cairo_line_to(cr_, x + 6, y + 6);
  cairo_move_to(cr_, x - 6, y + 6);
  cairo_line_to(cr_, x + 6, y - 6);
  cairo_stroke(cr_);
}

void TopView::drawScaleBar() {
  // A round length near a fifth of the map width.
  const double width = bounds_.size().x();
  double len = std::pow(10.0, std::floor(std::log10(width / 5.0)));
  if (len * 5 <= width / 5.0)
    len *= 5;
  else if (len * 2 <= width / 5.0)
    len *= 2;
  const double x0 = px(bounds_.min.x());
  const double y0 = py(bounds_.min.y()) + 22;
  cairo_set_source_rgb(cr_, 0, 0, 0);
  cairo_set_line_width(cr_, 3);
  cairo_move_to(cr_, x0, y0);
  cairo_line_to(cr_, x0 + len * scale_, y0);
  cairo_stroke(cr_);
  cairo_set_line_width(cr_, 1.5);
  for (double x : {x0, x0 + len * scale_}) {
    cairo_move_to(cr_, x, y0 - 5);
    cairo_line_to(cr_, x, y0 + 5);
  }
  cairo_stroke(cr_);
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, 13);
  cairo_move_to(cr_, x0 + len * scale_ + 8, y0 + 5);
  cairo_show_text(cr_, fmt::format("{:g} m", len).c_str());
}

void TopView::drawTitle(const std::string& text) {
  cairo_set_source_rgb(cr_, 0, 0, 0);
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, 14);
  cairo_move_to(cr_, margin_px_, 25);
  cairo_show_text(cr_, text.c_str());
}

void TopView::save(const std::string& png_path) const { writePng(surface_, png_path); }

}  // namespace swarmplan::viz
