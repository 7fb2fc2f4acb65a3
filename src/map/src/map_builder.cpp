#include "brigade/map/map_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "brigade/io/octomap_io.hpp"
#include "brigade/map/voxel_key.hpp"
#include "brigade/map/voxel_traversal.hpp"

namespace brigade::map {


MapBuilder::MapBuilder(const Eigen::Vector3d& min, const Eigen::Vector3d& max, MapBuilderParams params)
    : params_(params), geometry_(GridGeometry::covering(min, max, params.resolution_m)), hits_(geometry_.cellCount(), 0) {}

void MapBuilder::addPoints(const std::vector<Eigen::Vector3f>& points) {
  const double inv = 1.0 / params_.point_voxel_m;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3i c = geometry_.cellOf(p.cast<double>());
    if (!geometry_.contains(c)) continue;
    hits_[geometry_.indexOf(c)] = 2;
    auto& v = voxels_[voxelKey(p, inv)];
    v.sum += p.cast<double>();
    ++v.count;
  }
}

void MapBuilder::addRays(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3f>& points) {
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d to = p.cast<double>() - origin;
    const double len = to.norm();
    if (len < 1e-9) continue;
    const Eigen::Vector3i end = geometry_.cellOf(p.cast<double>());
    const double reach = std::min(len, params_.max_free_range_m);
    traverseVoxels(geometry_, origin, to / len, 0.0, geometry_.cellOf(origin), [&](const Eigen::Vector3i& c, double t) {
      if (t >= reach || c == end) return false;
      if (geometry_.contains(c)) {
        auto& h = hits_[geometry_.indexOf(c)];
        if (h == 0) h = 1;
      }
      return true;
    });
  }
}

VoxelGrid MapBuilder::grid() const {
  VoxelGrid g(geometry_);
  for (std::size_t i = 0; i < hits_.size(); ++i)
    if (hits_[i]) g.set(geometry_.cellAt(i), hits_[i] == 2 ? CellState::Occupied : CellState::Free);
  return g;
}

std::vector<Eigen::Vector3f> MapBuilder::points() const {
  std::vector<std::pair<std::uint64_t, Eigen::Vector3f>> keyed;
  keyed.reserve(voxels_.size());
  for (const auto& [k, v] : voxels_) keyed.emplace_back(k, (v.sum / v.count).cast<float>());
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });  // a fixed order
  std::vector<Eigen::Vector3f> out;
  out.reserve(keyed.size());
  for (const auto& [k, p] : keyed) out.push_back(p);
  return out;
}

void MapBuilder::writeOctomap(const std::filesystem::path& path) const {
  std::vector<Eigen::Vector3d> occupied, free;
  for (std::size_t i = 0; i < hits_.size(); ++i) {
    if (hits_[i] == 2) occupied.push_back(geometry_.centerOf(geometry_.cellAt(i)));
    else if (hits_[i] == 1) free.push_back(geometry_.centerOf(geometry_.cellAt(i)));
  }
  io::writeOctomap(path, geometry_.resolution, occupied, free);
}

}  // namespace brigade::map
