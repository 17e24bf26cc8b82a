// Simulated pinhole depth camera rendering the ground-truth obstacles by analytic ray casting.
//
// Camera frame (= body frame of the mount): x forward along the optical axis, y left, z up. Pixel
// (u, v) has u growing to the right (towards -y) and v growing downwards (towards -z), row 0 at
// the top; its ray passes through the pixel centre (u + 0.5, v + 0.5). Square pixels, principal
// point at the image centre: fx = fy = (width / 2) / tan(hfov / 2).
//
// Depth convention: RAY LENGTH (Euclidean range from the camera centre to the hit along the
// pixel's ray), not z-depth. A pixel with no surface within max_range_m holds +infinity.
//
// Scene: the obstacle shapes plus a floor plane at z = bounds.min.z (seen from above only). There
// is no ceiling and there are no side walls: rays leaving the bounds see nothing.
#pragma once

#include <cstddef>
#include <vector>

#include "swarmplan/common/params.h"
#include "swarmplan/common/rng.h"
#include "swarmplan/common/types.h"
#include "swarmplan/map/obstacles.h"

namespace swarmplan::perception {

struct DepthCameraOptions {
  int width_px = 160;
  int height_px = 120;
  double horizontal_fov_deg = 90.0;  ///< vertical fov follows from square pixels (73.7 deg)
  double max_range_m = 5.0;          ///< surfaces farther than this are not seen
  double rate_hz = 15.0;             ///< stored only; the caller schedules frames
  /// Gaussian range noise on every hit, stddev = noise_stddev_m + noise_stddev_per_m * range.
  /// Draws come from the Rng passed to render(), one per hit pixel in row-major order.
  double noise_stddev_m = 0.0;
  double noise_stddev_per_m = 0.0;  ///< range-proportional part (metres of stddev per metre)
  bool render_floor = true;         ///< floor plane at z = bounds.min.z
};

/// The perception.camera section of a scenario (render_floor is no key: the floor is always
/// seen).
const ParamTable<DepthCameraOptions>& depthCameraParams();

/// One frame: ranges per pixel plus everything needed to turn it back into rays.
struct DepthImage {
  int width_px = 0;
  int height_px = 0;
  /// Ray length in metres, row-major (index v * width_px + u); +infinity when nothing was hit.
  /// With noise a value may exceed max_range_m slightly; fusion then treats it as no hit.
  std::vector<float> depth_m;
  Vec3 position = Vec3::Zero();               ///< camera centre, world frame
  Mat3 world_from_camera = Mat3::Identity();  ///< columns: camera x, y, z axes in world
  double fx_px = 1.0;                         ///< focal length in pixels (fx = fy)
  double cx_px = 0.0;                         ///< principal point
  double cy_px = 0.0;
  double max_range_m = 0.0;

  [[nodiscard]] float depth(int u, int v) const {
    return depth_m[static_cast<std::size_t>(v) * width_px + u];
  }
  /// Unnormalised ray direction of pixel (u, v) in the camera frame, x component 1.
  [[nodiscard]] Vec3 rayCamera(int u, int v) const {
    return Vec3(1.0, (cx_px - (u + 0.5)) / fx_px, (cy_px - (v + 0.5)) / fx_px);
  }
  /// Unit ray direction of pixel (u, v) in the world frame.
  [[nodiscard]] Vec3 rayWorld(int u, int v) const {
    return (world_from_camera * rayCamera(u, v)).normalized();
  }
};

/// Camera orientation looking along yaw (about world z) and pitch (positive nose down), no roll.
Mat3 cameraRotation(double yaw_rad, double pitch_rad = 0.0);

class DepthCamera {
 public:
  /// Throws UsageError on non-positive sizes, fov outside (0, 180) deg, bad range or noise.
  explicit DepthCamera(const DepthCameraOptions& options = {});

  [[nodiscard]] const DepthCameraOptions& options() const { return options_; }
  [[nodiscard]] double periodS() const { return 1.0 / options_.rate_hz; }

  /// Renders the frame seen from `position` with orientation `world_from_camera` (orthonormal,
  /// det +1). A level camera (camera z = world z) renders column by column, sharing the
  /// horizontal intersections of a column; any other pose casts every pixel separately. Obstacles
  /// are culled by their bounding-box distance to the camera first. `rng` is used only when noise
  /// is enabled.
  [[nodiscard]] DepthImage render(const Vec3& position, const Mat3& world_from_camera,
                                  const std::vector<map::Obstacle>& obstacles,
                                  const map::Bounds& bounds, Rng& rng) const;

 private:
  DepthCameraOptions options_;
  double fx_px_;
};

/// World-frame points of the pixels that hit something within max range, every `stride` pixels
/// along both image axes.
std::vector<Vec3> toPointCloud(const DepthImage& image, int stride = 1);

}  // namespace swarmplan::perception
