#pragma once
// Sensor messages, shaped after their ROS counterparts (sensor_msgs) so the DDS transport can map
// them one to one.

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "brigade/msgs/header.hpp"

namespace brigade::msgs {

/// One 3D scan in the sensor frame. Columns are optional: empty means the source did not have it
/// (a PCD with xyz only), otherwise they have one entry per point.
struct PointCloud {
  Header header;
  std::vector<Eigen::Vector3f> points;
  std::vector<float> intensity;
  std::vector<std::uint16_t> ring;  ///< laser ring, 0 = lowest beam
  std::vector<float> time;          ///< seconds since header.stamp (start of the sweep)

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool hasIntensity() const { return !intensity.empty(); }
  bool hasRing() const { return !ring.empty(); }
  bool hasTime() const { return !time.empty(); }
  /// True when every present column has one entry per point.
  bool consistent() const {
    const auto n = points.size();
    return (intensity.empty() || intensity.size() == n) && (ring.empty() || ring.size() == n) &&
           (time.empty() || time.size() == n);
  }
};

/// A planar scan (sensor_msgs/LaserScan): ranges counter-clockwise from angle_min, NaN where
/// nothing returned.
struct LaserScan {
  Header header;
  float angle_min = 0;
  float angle_increment = 0;
  float range_min = 0;
  float range_max = 0;
  float scan_time = 0;  ///< seconds per sweep
  std::vector<float> ranges;
};

/// Joint angles of a pan & tilt unit (pan positive to the left, tilt positive down) [rad].
struct PanTiltState {
  Header header;
  double pan = 0;
  double tilt = 0;
};

/// Pinhole intrinsics in pixels; the optical frame is z forward, x right, y down (REP 103).
struct CameraIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

/// A radiometric image: one temperature in degrees Celsius per pixel, row-major.
struct ThermalImage {
  Header header;
  int width = 0;
  int height = 0;
  CameraIntrinsics intrinsics;
  std::vector<float> celsius;

  float at(int u, int v) const { return celsius[static_cast<std::size_t>(v) * width + u]; }
  float& at(int u, int v) { return celsius[static_cast<std::size_t>(v) * width + u]; }
};

/// Orientation from the AHRS (yaw from the magnetometer), body rates and accelerations.
struct Imu {
  Header header;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();     ///< rad/s, body frame
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();  ///< m/s^2, body frame
};

/// The control station's anemometer (a weather mast by the take-off zone): the air's velocity,
/// where it blows to, in the map frame's axes (ENU) [m/s].
struct Wind {
  Header header;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double variance = 0;  ///< per horizontal axis, of this one reading [m^2/s^2]
};

/// Height above the ground below the robot (laser or radar altimeter).
struct Altitude {
  Header header;
  double height_m = 0;
  double variance = 0;
};

/// A GNSS fix (sensor_msgs/NavSatFix); `status` below 0 means no fix.
struct GpsFix {
  Header header;
  enum class Status : std::int8_t { NoFix = -1, Fix = 0, SbasFix = 1, GbasFix = 2 };
  Status status = Status::NoFix;
  double latitude_deg = 0;
  double longitude_deg = 0;
  double altitude_m = 0;
  Eigen::Matrix3d position_covariance = Eigen::Matrix3d::Zero();  ///< ENU, m^2
};

}  // namespace brigade::msgs
