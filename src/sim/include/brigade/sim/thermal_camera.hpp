#pragma once
// A radiometric thermal camera (Seek Thermal class: 320 x 240, 32 deg, about 9 Hz, -40..330 deg C).
// Rendering without one ray per pixel: the background (walls, ground, distractors, sky) comes from
// a coarse cast every `background_step` pixels, filled to the nearest sample, since surfaces have
// one temperature each; hot objects (plates, discs, flames) are intersected analytically per
// pixel of their projected footprint, and their occlusion is read from the coarse depth, with a
// real ray only where the neighbouring samples disagree (an occluder's edge).

#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/angles.hpp"
#include "brigade/core/params.hpp"
#include "brigade/core/random.hpp"
#include "brigade/msgs/sensors.hpp"
#include "brigade/sim/fires.hpp"
#include "brigade/sim/hot_objects.hpp"
#include "brigade/sim/ray_caster.hpp"

namespace brigade::sim {

struct ThermalCameraParams {
  std::string name = "front";
  std::string mount = "body";  ///< body, or pan_tilt (UGV: the unit that also aims the hose)
  Eigen::Vector3d offset{0.2, 0.0, 0.0};        ///< position on its mount [m]
  Eigen::Vector3d roll_pitch_yaw_deg{0.0, 0.0, 0.0};  ///< camera x looks forward; pitch > 0 looks down
  int width = 320;
  int height = 240;
  double hfov_deg = 32.0;
  double rate_hz = 9.0;
  double noise_celsius = 0.3;
  double dead_pixel_fraction = 0.0005;
  double dead_pixel_celsius = -40.0;
  double min_celsius = -40.0;  ///< radiometric range of the Seek: readings saturate outside
  double max_celsius = 330.0;
  double max_range_m = 80.0;
  int background_step = 4;  ///< pixels between background samples (1 = one ray per pixel)
  void visit(ParamVisitor& v) {
    v.value("name", name, "camera name (topic R/thermal/<name>/image)");
    v.choice("mount", mount, "what carries the camera", {"body", "pan_tilt"});
    v.value("offset", offset, "position on the mount [m]");
    v.value("roll_pitch_yaw_deg", roll_pitch_yaw_deg, "orientation on the mount, Z-Y-X [deg]; pitch 90 looks straight down");
    v.value("width", width, "image width [px]", {.min = 8, .max = 4096});
    v.value("height", height, "image height [px]", {.min = 8, .max = 4096});
    v.value("hfov_deg", hfov_deg, "horizontal field of view [deg]", {.min = 1.0, .max = 170.0});
    v.value("rate_hz", rate_hz, "frame rate [Hz]", positive<double>());
    v.value("noise_celsius", noise_celsius, "per-pixel noise std [deg C]", {.min = 0.0, .max = 50.0});
    v.value("dead_pixel_fraction", dead_pixel_fraction, "share of pixels stuck at dead_pixel_celsius", {.min = 0.0, .max = 0.1});
    v.value("dead_pixel_celsius", dead_pixel_celsius, "reading of a dead pixel [deg C]");
    v.value("min_celsius", min_celsius, "lowest reading [deg C]");
    v.value("max_celsius", max_celsius, "highest reading [deg C]");
    v.value("max_range_m", max_range_m, "farthest surface rendered; beyond is sky [m]", positive<double>());
    v.value("background_step", background_step, "pixels between background rays", {.min = 1, .max = 32});
    v.check(max_celsius > min_celsius, "max_celsius", "must be above min_celsius");
  }
};

/// How a fire looks at one instant: its flame (flickering), the blankets lying on it and where
/// water has cooled its plate.
struct FireAppearance {
  double flame_height_m = 0.0;
  double flame_celsius = 0.0;
  std::vector<GroundCover> covers;
  /// Cooling of the hot face [deg C] on a cooling_cells x cooling_cells grid over its square
  /// [-half, half]^2 in face coordinates, row-major in v; empty: dry.
  std::vector<float> cooling;
  int cooling_cells = 0;
  double coolingAt(const Eigen::Vector2d& uv, double half_size_m) const;
};

/// The world as a thermal camera sees it.
struct ThermalScene {
  const World* world = nullptr;
  const RayCaster* caster = nullptr;
  std::span<const Fire> fires;
  std::span<const FireAppearance> appearance;  ///< one per fire
  std::span<const HotSpot> hot_spots;          ///< hot things that are not fires, as this camera sees them
};

class ThermalCamera {
 public:
  /// `stream` fixes the dead pixels of this camera and draws its noise.
  ThermalCamera(ThermalCameraParams params, const RandomStream& stream);

  const ThermalCameraParams& params() const { return params_; }
  msgs::CameraIntrinsics intrinsics() const { return intrinsics_; }
  /// The camera's pose on its mount (x forward, REP 103 body convention).
  Pose3 mountPose() const;
  /// Unit ray of pixel (u, v) in the camera frame (x forward, y left, z up).
  Eigen::Vector3f pixelRay(int u, int v) const { return rays_[static_cast<std::size_t>(v) * params_.width + u]; }
  /// Pixel containing a point given in the camera frame; false when behind or outside the image.
  bool project(const Eigen::Vector3d& p_camera, int& u, int& v) const;

  struct Frame {
    msgs::ThermalImage image;
    std::vector<int> fire_pixels;  ///< per fire: pixels where its plate, disc or flame is visible
  };
  /// One image from `camera_pose` (the camera frame in the world). The image is in the optical
  /// frame `frame_id` (z forward, x right, y down); `frame_index` keys the noise.
  Frame render(const ThermalScene& scene, const Pose3& camera_pose, Time stamp, std::uint64_t frame_index,
               const std::string& frame_id) const;

 private:
  ThermalCameraParams params_;
  msgs::CameraIntrinsics intrinsics_;
  std::vector<Eigen::Vector3f> rays_;
  std::vector<std::uint32_t> dead_pixels_;
  RandomStream stream_;
};

}  // namespace brigade::sim
