#pragma once
// IMU with magnetometer yaw, altimeter and GPS, with the faults the paper met: a compass bias and
// local magnetic distortion, GPS drifting at constant velocity for minutes, a sudden 15 m jump,
// and no fix where the building hides the sky.

#include <vector>

#include <optional>

#include "brigade/core/angles.hpp"
#include "brigade/core/geodesy.hpp"
#include "brigade/core/params.hpp"
#include "brigade/core/random.hpp"
#include "brigade/msgs/sensors.hpp"
#include "brigade/sim/ray_caster.hpp"

namespace brigade::sim {

struct ImuParams {
  double rate_hz = 100.0;
  double roll_pitch_noise_rad = 0.005;
  double yaw_noise_rad = 0.01;
  double yaw_bias_rad = 0.03;           ///< compass calibration error, constant per trial
  double yaw_distortion_rad = 0.05;     ///< amplitude of the local magnetic distortion
  double distortion_wavelength_m = 20;  ///< its spatial scale
  double gyro_noise_rad_s = 0.002;
  double accel_noise_m_s2 = 0.05;
  void visit(ParamVisitor& v) {
    v.value("rate_hz", rate_hz, "output rate [Hz]", positive<double>());
    v.value("roll_pitch_noise_rad", roll_pitch_noise_rad, "roll/pitch noise std [rad]", {.min = 0.0});
    v.value("yaw_noise_rad", yaw_noise_rad, "compass yaw noise std [rad]", {.min = 0.0});
    v.value("yaw_bias_rad", yaw_bias_rad, "compass yaw bias [rad]", {.min = -3.2, .max = 3.2});
    v.value("yaw_distortion_rad", yaw_distortion_rad, "local magnetic distortion amplitude [rad]", {.min = 0.0});
    v.value("distortion_wavelength_m", distortion_wavelength_m, "spatial scale of the distortion [m]", positive<double>());
    v.value("gyro_noise_rad_s", gyro_noise_rad_s, "gyro noise std [rad/s]", {.min = 0.0});
    v.value("accel_noise_m_s2", accel_noise_m_s2, "accelerometer noise std [m/s^2]", {.min = 0.0});
  }
};

struct AltimeterParams {
  double rate_hz = 20.0;
  double noise_m = 0.03;
  double max_range_m = 40.0;
  void visit(ParamVisitor& v) {
    v.value("rate_hz", rate_hz, "output rate [Hz]", positive<double>());
    v.value("noise_m", noise_m, "noise std [m]", {.min = 0.0});
    v.value("max_range_m", max_range_m, "largest height it measures [m]", positive<double>());
  }
};

/// A GPS fault over [start_s, end_s) of simulated time.
struct GpsFault {
  std::string kind = "drift";                      ///< drift, jump or dropout
  double start_s = 0;
  double end_s = 0;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< drift: error growth [m/s] (ENU)
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();    ///< jump: error [m] (ENU)
  void visit(ParamVisitor& v) {
    v.choice("kind", kind, "fault kind", {"drift", "jump", "dropout"});
    v.value("start_s", start_s, "start [s of simulated time]", {.min = 0.0});
    v.value("end_s", end_s, "end [s of simulated time]", {.min = 0.0});
    v.value("velocity", velocity, "drift: how fast the error grows [m/s, ENU]");
    v.value("offset", offset, "jump: the sudden error [m, ENU]");
    v.check(end_s > start_s, "end_s", "must be after start_s");
  }
};

struct GpsParams {
  double rate_hz = 5.0;
  double noise_m = 0.5;        ///< horizontal std; vertical is twice that
  double multipath_m = 1.5;    ///< extra std per satellite the geometry hides
  int satellites = 9;          ///< pseudo-satellites at fixed directions per trial
  int min_satellites = 5;      ///< fewer visible: no fix
  std::vector<GpsFault> faults;
  void visit(ParamVisitor& v) {
    v.value("rate_hz", rate_hz, "output rate [Hz]", positive<double>());
    v.value("noise_m", noise_m, "horizontal noise std [m]", {.min = 0.0});
    v.value("multipath_m", multipath_m, "noise std added per hidden satellite [m]", {.min = 0.0});
    v.value("satellites", satellites, "satellites above the horizon", {.min = 4, .max = 32});
    v.value("min_satellites", min_satellites, "visible satellites needed for a fix", {.min = 1, .max = 32});
    v.list("faults", faults, "drifts, jumps and dropouts");
  }
};

class ImuModel {
 public:
  ImuModel(ImuParams params, RandomStream stream) : params_(params), stream_(stream) {}
  /// `count` numbers the output so noise does not depend on call order.
  msgs::Imu measure(const Pose3& truth, const Eigen::Vector3d& angular_velocity_body,
                    const Eigen::Vector3d& acceleration_world, Time stamp, std::uint64_t count) const;
  const ImuParams& params() const { return params_; }

 private:
  ImuParams params_;
  RandomStream stream_;
};

class AltimeterModel {
 public:
  AltimeterModel(AltimeterParams params, RandomStream stream) : params_(params), stream_(stream) {}
  /// Height above what lies below (cast straight down in the world frame); nullopt out of range.
  std::optional<msgs::Altitude> measure(const RayCaster& caster, const Eigen::Vector3d& position, Time stamp,
                                        std::uint64_t count) const;
  const AltimeterParams& params() const { return params_; }

 private:
  AltimeterParams params_;
  RandomStream stream_;
};

class GpsModel {
 public:
  GpsModel(GpsParams params, GeoPoint origin, RandomStream stream);
  msgs::GpsFix measure(const RayCaster& caster, const Eigen::Vector3d& position, Time stamp, std::uint64_t count) const;
  /// The fault error at time t (for tests and evaluation).
  Eigen::Vector3d faultError(double t) const;
  const LocalTangentPlane& plane() const { return plane_; }

 private:
  GpsParams params_;
  LocalTangentPlane plane_;
  RandomStream stream_;
  std::vector<Eigen::Vector3f> satellite_directions_;
};

}  // namespace brigade::sim
