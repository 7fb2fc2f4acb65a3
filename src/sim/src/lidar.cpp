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
  auto& rays = scratch_rays;
  auto& hits = scratch_hits;
  rays.resize(n);
  hits.resize(n);
  // The sensor pose is asked for at knots every kKnot columns and interpolated in between
  // (1.6 ms apart at 10 Hz: the motion between knots is linear to well below the range noise).
  constexpr int kKnot = 32;
  const int segments = (params_.columns - 1 + kKnot - 1) / kKnot;
  std::vector<Pose3> knots(static_cast<std::size_t>(segments) + 1);
  for (int k = 0; k <= segments; ++k) knots[k] = sensor_pose_at(columnTime(std::min(k * kKnot, params_.columns - 1)));
  tbb::parallel_for(tbb::blocked_range<int>(0, segments, 4), [&](const tbb::blocked_range<int>& range) {
    for (int k = range.begin(); k != range.end(); ++k) {
      const int c0 = k * kKnot, c1 = std::min(c0 + kKnot, params_.columns - 1);
      const Eigen::Quaterniond q0(knots[k].linear());
      Eigen::Quaterniond q1(knots[k + 1].linear());
      if (q0.dot(q1) < 0) q1.coeffs() = -q1.coeffs();
      for (int c = c0; c < (k + 1 == segments ? c1 + 1 : c1); ++c) {
        const double a = static_cast<double>(c - c0) / (c1 - c0);
        const Eigen::Vector3f origin = ((1 - a) * knots[k].translation() + a * knots[k + 1].translation()).cast<float>();
        // Normalised lerp: between knots the rotation is a few milliradians, where it equals slerp.
        const Eigen::Matrix3f rot = Eigen::Quaterniond(((1 - a) * q0.coeffs() + a * q1.coeffs()).normalized()).toRotationMatrix().cast<float>();
        for (int r = 0; r < params_.rings; ++r) {
          const std::size_t i = static_cast<std::size_t>(c) * params_.rings + r;
          rays[i] = Ray{origin, rot * directions_[i], static_cast<float>(params_.min_range_m), static_cast<float>(params_.max_range_m)};
        }
      }
    }
  });
  caster.cast(rays, hits);
  msgs::PointCloud cloud;
  cloud.header = {stamp, frame_id};
  cloud.points.reserve(n);
  cloud.ring.reserve(n);
  cloud.time.reserve(n);
  // Range noise from the shared normal table, one reader per 65536 rays: the numbers depend only
  // on the ray index.
  const float min_r = static_cast<float>(params_.min_range_m), max_r = static_cast<float>(params_.max_range_m);
  const float sigma = static_cast<float>(params_.range_noise_m);
  const auto& table = NormalTable::shared();
  for (std::size_t block = 0; block * NormalTable::kSize < n; ++block) {
    auto rng = noise.at(block);
    const auto normals = table.reader(rng);
    const std::size_t end = std::min(n, (block + 1) * NormalTable::kSize);
    for (std::size_t i = block * NormalTable::kSize; i < end; ++i) {
      if (!hits[i].hit()) continue;
      const float r = hits[i].t + sigma * normals[i];
      if (!(r >= min_r && r <= max_r)) continue;
      const int column = static_cast<int>(i / params_.rings);
      cloud.points.push_back(directions_[i] * r);
      cloud.ring.push_back(static_cast<std::uint16_t>(i % params_.rings));
      cloud.time.push_back(static_cast<float>(columnTime(column)));
    }
  }
  return cloud;
}

msgs::LaserScan PlanarLidarModel::scan(const RayCaster& caster, const Pose3& sensor_pose, Time stamp,
                                       const RandomStream& noise, const std::string& frame_id) const {
  msgs::LaserScan out;
  out.header = {stamp, frame_id};
  const double fov = params_.fov_deg * kPi / 180.0;
  out.angle_min = static_cast<float>(-fov / 2);
  out.angle_increment = static_cast<float>(fov / (params_.beams - 1));
  out.range_min = static_cast<float>(params_.min_range_m);
  out.range_max = static_cast<float>(params_.max_range_m);
  out.scan_time = static_cast<float>(1.0 / params_.rate_hz);
  std::vector<Ray> rays(static_cast<std::size_t>(params_.beams));
  std::vector<RayHit> hits(rays.size());
  const Eigen::Vector3f origin = sensor_pose.translation().cast<float>();
  const Eigen::Matrix3f rot = sensor_pose.linear().cast<float>();
  for (int i = 0; i < params_.beams; ++i) {
    const double a = -fov / 2 + fov * i / (params_.beams - 1);
    rays[static_cast<std::size_t>(i)] = Ray{origin, rot * Eigen::Vector3f(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)), 0.0f),
                                           static_cast<float>(params_.min_range_m), static_cast<float>(params_.max_range_m)};
  }
  caster.cast(rays, hits);
  out.ranges.resize(rays.size());
  auto rng = noise.at(0);
  const auto normals = NormalTable::shared().reader(rng);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    float r = std::numeric_limits<float>::quiet_NaN();
    if (hits[i].hit()) {
      r = hits[i].t + static_cast<float>(params_.range_noise_m) * normals[i];
      if (r < out.range_min || r > out.range_max) r = std::numeric_limits<float>::quiet_NaN();
    }
    out.ranges[i] = r;
  }
  return out;
}

}  // namespace brigade::sim
