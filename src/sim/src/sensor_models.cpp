#include "brigade/sim/sensor_models.hpp"

#include <cmath>

namespace brigade::sim {

msgs::Imu ImuModel::measure(const Pose3& truth, const Eigen::Vector3d& angular_velocity_body,
                            const Eigen::Vector3d& acceleration_world, Time stamp, std::uint64_t count) const {
  auto rng = stream_.at(count);
  const auto rpy = rollPitchYawOf(truth.linear());
  const Eigen::Vector3d p = truth.translation();
  const double k = 2 * kPi / params_.distortion_wavelength_m;
  const double distortion = params_.yaw_distortion_rad * std::sin(k * p.x()) * std::cos(k * p.y());
  msgs::Imu m;
  m.header = {stamp, "imu"};
  const double roll = rpy.roll + rng.normal(0, params_.roll_pitch_noise_rad);
  const double pitch = rpy.pitch + rng.normal(0, params_.roll_pitch_noise_rad);
  const double yaw = rpy.yaw + params_.yaw_bias_rad + distortion + rng.normal(0, params_.yaw_noise_rad);
  m.orientation = Eigen::Quaterniond(rotationFromRollPitchYaw(roll, pitch, wrapAngle(yaw)));
  for (int i = 0; i < 3; ++i) m.angular_velocity[i] = angular_velocity_body[i] + rng.normal(0, params_.gyro_noise_rad_s);
  const Eigen::Vector3d specific = truth.linear().transpose() * (acceleration_world + Eigen::Vector3d(0, 0, 9.81));
  for (int i = 0; i < 3; ++i) m.linear_acceleration[i] = specific[i] + rng.normal(0, params_.accel_noise_m_s2);
  return m;
}

std::optional<msgs::Altitude> AltimeterModel::measure(const RayCaster& caster, const Eigen::Vector3d& position,
                                                      Time stamp, std::uint64_t count) const {
  const auto hit = caster.cast(Ray{position.cast<float>(), {0, 0, -1}, 0.05f, static_cast<float>(params_.max_range_m)});
  if (!hit.hit()) return std::nullopt;
  auto rng = stream_.at(count);
  return msgs::Altitude{{stamp, "altimeter"}, hit.t + rng.normal(0, params_.noise_m), params_.noise_m * params_.noise_m};
}

GpsModel::GpsModel(GpsParams params, GeoPoint origin, RandomStream stream)
    : params_(std::move(params)), plane_(origin), stream_(stream) {
  // Satellite directions drawn once per trial, spread in azimuth, 15-80 deg above the horizon.
  auto rng = stream_.child("constellation").at(0);
  for (int i = 0; i < params_.satellites; ++i) {
    const double az = 2 * kPi * (i + rng.uniform()) / params_.satellites;
    const double el = (15 + 65 * rng.uniform()) * kPi / 180;
    satellite_directions_.emplace_back(static_cast<float>(std::cos(el) * std::cos(az)),
                                       static_cast<float>(std::cos(el) * std::sin(az)), static_cast<float>(std::sin(el)));
  }
}

Eigen::Vector3d GpsModel::faultError(double t) const {
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  for (const auto& f : params_.faults) {
    if (t < f.start_s || t >= f.end_s) continue;
    if (f.kind == "drift") e += f.velocity * (t - f.start_s);
    if (f.kind == "jump") e += f.offset;
  }
  return e;
}

msgs::GpsFix GpsModel::measure(const RayCaster& caster, const Eigen::Vector3d& position, Time stamp,
                               std::uint64_t count) const {
  msgs::GpsFix fix;
  fix.header = {stamp, "gps"};
  const double t = stamp.seconds();
  for (const auto& f : params_.faults) {
    if (f.kind == "dropout" && t >= f.start_s && t < f.end_s) return fix;  // NoFix
  }
  int hidden = 0;
  for (const auto& d : satellite_directions_) {
    if (caster.cast(Ray{position.cast<float>(), d, 0.3f, 500.0f}).hit()) ++hidden;
  }
  if (params_.satellites - hidden < params_.min_satellites) return fix;
  auto rng = stream_.at(count);
  const double sigma = std::sqrt(params_.noise_m * params_.noise_m + hidden * params_.multipath_m * params_.multipath_m);
  const Eigen::Vector3d noisy = position + faultError(t) + Eigen::Vector3d(rng.normal(0, sigma), rng.normal(0, sigma), rng.normal(0, 2 * sigma));
  const GeoPoint g = plane_.toGeodetic(noisy);
  fix.status = msgs::GpsFix::Status::Fix;
  fix.latitude_deg = g.latitude_deg;
  fix.longitude_deg = g.longitude_deg;
  fix.altitude_m = g.altitude_m;
  fix.position_covariance = Eigen::Vector3d(sigma * sigma, sigma * sigma, 4 * sigma * sigma).asDiagonal();
  return fix;
}

}  // namespace brigade::sim
