// Top-view PNG pictures (Cairo): obstacles, starts, goals, paths and a scale bar.
#pragma once

#include <memory>
#include <string>

#include "swarmplan/common/types.h"
#include "swarmplan/map/obstacles.h"

typedef struct _cairo_surface cairo_surface_t;
typedef struct _cairo cairo_t;

namespace swarmplan::viz {

struct Rgb {
  double r = 0, g = 0, b = 0;
};

/// A distinct colour for agent i (cycles through a 10-colour palette).
Rgb agentColor(int i);

class TopView {
 public:
  /// Canvas covering `bounds` in x-y at `px_per_m` pixels per metre (less for maps so large that
  /// the picture would exceed 16000 px a side or 64 megapixels), with a margin for labels.
  TopView(const map::Bounds& bounds, double px_per_m = 25.0);
  ~TopView();
  TopView(const TopView&) = delete;
  TopView& operator=(const TopView&) = delete;

  void drawObstacles(const map::WorldMap& world);
  void drawPath(const Path& path, Rgb color, double width_px, double alpha = 1.0);
  void drawStart(const Vec3& p, Rgb color, const std::string& label);
  void drawGoal(const Vec3& p, Rgb color);
  void drawCircle(const Vec3& center, double radius_m, Rgb color, double alpha);
  void drawScaleBar();
  void drawTitle(const std::string& text);
  /// Writes the PNG; throws std::runtime_error when the file cannot be written.
  void save(const std::string& png_path) const;

 private:
  [[nodiscard]] double px(double x) const;
  [[nodiscard]] double py(double y) const;

  map::Bounds bounds_;
  double scale_;
  double margin_px_ = 40.0;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

}  // namespace swarmplan::viz
