#include "brigade/sim/lidar.hpp"

#include <cmath>

namespace brigade::sim {

LidarModel::LidarModel(LidarParams params) : params_(params) {
  directions_.resize(raysPerScan());
  const double fov = params_.vertical_fov_deg * kPi / 180.0;
  for (int c = 0; c < params_.columns; ++c) {
    const double azimuth = -2.0 * kPi * c / params_.columns;  // clockwise from +x
    for (int r = 0; r < params_.rings; ++r) {
      const double elevation = params_.rings == 1 ? 0.0 : -fov / 2 + fov * r / (params_.rings - 1);
      directions_[static_cast<std::size_t>(c) * params_.rings + r] =
          Eigen::Vector3f(static_cast<float>(std::cos(elevation) * std::cos(azimuth)),
                          static_cast<float>(std::cos(elevation) * std::sin(azimuth)),
                          static_cast<float>(std::sin(elevation)));
    }
  }
}

msgs::PointCloud LidarModel::scan(const RayCaster& caster, const std::function<Pose3(double)>& sensor_pose_at,
                                  Time stamp, const RandomStream& noise, const std::string& frame_id) const {
  const std::size_t n = raysPerScan();
  std::vector<Ray> rays(n);
  for (int c = 0; c < params_.columns; ++c) {
    const Pose3 pose = sensor_pose_at(columnTime(c));
    const Eigen::Vector3f origin = pose.translation().cast<float>();
    const Eigen::Matrix3f rot = pose.linear().cast<float>();
    for (int r = 0; r < params_.rings; ++r) {
      const std::size_t i = static_cast<std::size_t>(c) * params_.rings + r;
      rays[i] = Ray{origin, rot * directions_[i], static_cast<float>(params_.min_range_m), static_cast<float>(params_.max_range_m)};
    }
  }
  std::vector<RayHit> hits(n);
  caster.cast(rays, hits);
  msgs::PointCloud cloud;
  cloud.header = {stamp, frame_id};
  cloud.points.reserve(n);
  cloud.ring.reserve(n);
  cloud.time.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!hits[i].hit()) continue;
    double range = hits[i].t;
    if (params_.range_noise_m > 0) range += noise.at(i).normal(0.0, params_.range_noise_m);
    if (range < params_.min_range_m || range > params_.max_range_m) continue;
    const int column = static_cast<int>(i / params_.rings);
    cloud.points.push_back(directions_[i] * static_cast<float>(range));
    cloud.ring.push_back(static_cast<std::uint16_t>(i % params_.rings));
    cloud.time.push_back(static_cast<float>(columnTime(column)));
  }
  return cloud;
}

}  // namespace brigade::sim
