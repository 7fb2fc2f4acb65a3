#pragma once
// A spinning multi-ring LIDAR (Ouster OS1-16 by default). Columns fire one after another over the
// sweep, and each column is cast from the sensor pose at its own firing time, so a moving sensor
// produces a skewed scan exactly as the real one does: odometry must deskew.

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/angles.hpp"
#include "brigade/core/params.hpp"
#include "brigade/core/random.hpp"
#include "brigade/msgs/sensors.hpp"
#include "brigade/sim/ray_caster.hpp"

namespace brigade::sim {

struct LidarParams {
  int rings = 16;
  double vertical_fov_deg = 33.2;  ///< OS1-16: beams evenly spread, symmetric about horizontal
  int columns = 2048;
  double rate_hz = 10.0;
  double min_range_m = 0.2;
  double max_range_m = 120.0;
  double range_noise_m = 0.015;  ///< standard deviation (OS1 precision 1.5-5 cm)
  void visit(ParamVisitor& v) {
    v.value("rings", rings, "number of laser rings", {.min = 1, .max = 128});
    v.value("vertical_fov_deg", vertical_fov_deg, "vertical field of view [deg]", {.min = 0.0, .max = 180.0});
    v.value("columns", columns, "columns (firings) per sweep", {.min = 16, .max = 8192});
    v.value("rate_hz", rate_hz, "sweeps per second [Hz]", positive<double>());
    v.value("min_range_m", min_range_m, "closest return [m]", {.min = 0.0});
    v.value("max_range_m", max_range_m, "farthest return [m]", positive<double>());
    v.value("range_noise_m", range_noise_m, "range noise standard deviation [m]", {.min = 0.0, .max = 1.0});
    v.check(max_range_m > min_range_m, "max_range_m", "must be above min_range_m");
  }
};

class LidarModel {
 public:
  explicit LidarModel(LidarParams params);

  const LidarParams& params() const { return params_; }
  std::size_t raysPerScan() const { return static_cast<std::size_t>(params_.rings) * params_.columns; }
  double sweepSeconds() const { return 1.0 / params_.rate_hz; }
  /// Unit direction in the sensor frame of ray `column * rings + ring`. Columns sweep clockwise
  /// seen from above (as an OS1 spins), column 0 looking along +x; ring 0 is the lowest beam.
  const Eigen::Vector3f& direction(std::size_t ray) const { return directions_[ray]; }
  /// Seconds after the sweep start at which `column` fires.
  double columnTime(int column) const { return column * sweepSeconds() / params_.columns; }

  /// One sweep. `sensor_pose_at(dt)` is the sensor's world pose dt seconds after `stamp`. Points
  /// are in the sensor frame of their own firing time; rays without a return (nothing within
  /// range) are left out. Noise comes from `noise.at(ray)`, so the scan does not depend on
  /// threads. The header frame id is `frame_id`.
  msgs::PointCloud scan(const RayCaster& caster, const std::function<Pose3(double)>& sensor_pose_at,
                        Time stamp, const RandomStream& noise, const std::string& frame_id) const;

 private:
  LidarParams params_;
  std::vector<Eigen::Vector3f> directions_;
};

/// A planar scanning rangefinder (Hokuyo UTM-30LX by default: 270 deg, 0.25 deg steps, 40 Hz,
/// 0.1-30 m). Its sweep lasts 25 ms, so it is cast from the pose at mid-sweep.
struct PlanarLidarParams {
  bool enabled = false;
  Eigen::Vector3d offset{0.35, 0.0, 0.35};  ///< on the body [m]
  double fov_deg = 270.0;
  int beams = 1081;
  double rate_hz = 40.0;
  double min_range_m = 0.1;
  double max_range_m = 30.0;
  double range_noise_m = 0.01;
  void visit(ParamVisitor& v) {
    v.value("enabled", enabled, "the platform carries this sensor");
    v.value("offset", offset, "position on the body [m]");
    v.value("fov_deg", fov_deg, "angular field, centred on the body x axis [deg]", {.min = 1.0, .max = 360.0});
    v.value("beams", beams, "beams per sweep", {.min = 2, .max = 100000});
    v.value("rate_hz", rate_hz, "sweeps per second [Hz]", positive<double>());
    v.value("min_range_m", min_range_m, "closest return [m]", {.min = 0.0});
    v.value("max_range_m", max_range_m, "farthest return [m]", positive<double>());
    v.value("range_noise_m", range_noise_m, "range noise std [m]", {.min = 0.0, .max = 1.0});
    v.check(max_range_m > min_range_m, "max_range_m", "must be above min_range_m");
  }
};

class PlanarLidarModel {
 public:
  explicit PlanarLidarModel(PlanarLidarParams params) : params_(params) {}
  const PlanarLidarParams& params() const { return params_; }
  /// One sweep from `sensor_pose` (world), beams counter-clockwise from -fov/2.
  msgs::LaserScan scan(const RayCaster& caster, const Pose3& sensor_pose, Time stamp, const RandomStream& noise,
                       const std::string& frame_id) const;

 private:
  PlanarLidarParams params_;
};

}  // namespace brigade::sim
