#include "brigade/sim/lidar.hpp"

#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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
  // Scratch buffers reused across scans: fresh megabyte allocations per scan cost more in page
  // faults than the casting itself.
  // (References, because a lambda run on a TBB worker would see that worker's thread_locals.)
  thread_local std::vector<Ray> scratch_rays;
  thread_local std::vector<RayHit> scratch_hits;
  thread_local std::vector<float> scratch_ranges;
  auto& rays = scratch_rays;
  auto& hits = scratch_hits;
  auto& ranges = scratch_ranges;
  rays.resize(n);
  hits.resize(n);
  for (int c = 0; c < params_.columns; ++c) {
    const Pose3 pose = sensor_pose_at(columnTime(c));
    const Eigen::Vector3f origin = pose.translation().cast<float>();
    const Eigen::Matrix3f rot = pose.linear().cast<float>();
    for (int r = 0; r < params_.rings; ++r) {
      const std::size_t i = static_cast<std::size_t>(c) * params_.rings + r;
      rays[i] = Ray{origin, rot * directions_[i], static_cast<float>(params_.min_range_m), static_cast<float>(params_.max_range_m)};
    }
  }
  caster.cast(rays, hits);
  // Ranges with noise, in parallel: ray pairs share one counter-based draw (Box-Muller gives two
  // normals), so the numbers depend only on the ray index.
  ranges.resize(n);
  const float min_r = static_cast<float>(params_.min_range_m), max_r = static_cast<float>(params_.max_range_m);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, (n + 1) / 2, 512), [&](const tbb::blocked_range<std::size_t>& pairs) {
    for (std::size_t k = pairs.begin(); k != pairs.end(); ++k) {
      auto rng = noise.at(k);
      for (std::size_t i = 2 * k; i < std::min(n, 2 * k + 2); ++i) {
        float r = std::numeric_limits<float>::quiet_NaN();
        if (hits[i].hit()) {
          r = hits[i].t;
          if (params_.range_noise_m > 0) r += static_cast<float>(rng.normal(0.0, params_.range_noise_m));
          if (r < min_r || r > max_r) r = std::numeric_limits<float>::quiet_NaN();
        }
        ranges[i] = r;
      }
    }
  });
  msgs::PointCloud cloud;
  cloud.header = {stamp, frame_id};
  cloud.points.reserve(n);
  cloud.ring.reserve(n);
  cloud.time.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isnan(ranges[i])) continue;
    const int column = static_cast<int>(i / params_.rings);
    cloud.points.push_back(directions_[i] * ranges[i]);
    cloud.ring.push_back(static_cast<std::uint16_t>(i % params_.rings));
    cloud.time.push_back(static_cast<float>(columnTime(column)));
  }
  return cloud;
}

}  // namespace brigade::sim
