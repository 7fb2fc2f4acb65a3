#include "brigade/odometry/feature_map.hpp"

#include <algorithm>

#include "brigade/map/voxel_key.hpp"

namespace brigade::odometry {

FeatureMap::FeatureMap(double voxel_m, double radius_m, double rebuild_fraction)
    : voxel_(voxel_m), inverse_voxel_(static_cast<float>(1.0 / voxel_m)), radius_(radius_m),
      rebuild_fraction_(rebuild_fraction) {}

void FeatureMap::insert(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& centre) {
  bool added = false;
  for (const auto& p : points) {
    if (occupied_.insert(map::voxelKey(p, inverse_voxel_)).second) {
      recent_points_.push_back(p);
      added = true;
    }
  }
  if (!added) return;
  if (static_cast<double>(recent_points_.size()) > rebuild_fraction_ * static_cast<double>(main_.size()))
    rebuild(centre);
  else
    recent_.build(recent_points_);
}

void FeatureMap::rebuild(const Eigen::Vector3f& centre) {
  std::vector<Eigen::Vector3f> all;
  all.reserve(main_.size() + recent_points_.size());
  const float r2 = static_cast<float>(radius_ * radius_);
  auto keep = [&](const Eigen::Vector3f& p) {
    if ((p - centre).squaredNorm() <= r2)
      all.push_back(p);
    else
      occupied_.erase(map::voxelKey(p, inverse_voxel_));
  };
  for (const auto& p : main_.points()) keep(p);
  for (const auto& p : recent_points_) keep(p);
  recent_points_.clear();
  recent_.build({});
  main_.build(std::move(all));
}

std::size_t FeatureMap::nearest(const Eigen::Vector3f& query, std::size_t k, Eigen::Vector3f* out,
                                float* sq_distances) const {
  constexpr std::size_t kMax = 32;
  k = std::min(k, kMax);
  std::uint32_t ia[kMax], ib[kMax];
  float da[kMax], db[kMax];
  const std::size_t na = main_.nearest(query, k, ia, da);
  const std::size_t nb = recent_.nearest(query, k, ib, db);
  std::size_t a = 0, b = 0, n = 0;
  while (n < k && (a < na || b < nb)) {
    if (b >= nb || (a < na && da[a] <= db[b])) {
      out[n] = main_.point(ia[a]);
      sq_distances[n++] = da[a++];
    } else {
      out[n] = recent_.point(ib[b]);
      sq_distances[n++] = db[b++];
    }
  }
  return n;
}

std::vector<Eigen::Vector3f> FeatureMap::points() const {
  std::vector<Eigen::Vector3f> all = main_.points();
  all.insert(all.end(), recent_points_.begin(), recent_points_.end());
  return all;
}

}  // namespace brigade::odometry
