#include "brigade/map/map_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "brigade/io/octomap_io.hpp"

namespace brigade::map {

namespace {
std::uint64_t voxelKey(const Eigen::Vector3f& p, double inverse) {
  auto axis = [&](float v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inverse)) + (1 << 20)) & 0x1fffff;
  };
  return axis(p.x()) | (axis(p.y()) << 21) | (axis(p.z()) << 42);
}
}  // namespace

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
  const double res = geometry_.resolution;
  const Eigen::Vector3d o = (origin - geometry_.origin) / res;  // in cell units
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    Eigen::Vector3d d = (p.cast<double>() - origin) / res;
    const double len = d.norm();
    if (len < 1e-9) continue;
    const Eigen::Vector3i end = geometry_.cellOf(p.cast<double>());
    const double reach = std::min(len, params_.max_free_range_m / res);
    d /= len;
    // Amanatides-Woo traversal from the origin's cell towards the point.
    Eigen::Vector3i c(static_cast<int>(std::floor(o.x())), static_cast<int>(std::floor(o.y())), static_cast<int>(std::floor(o.z())));
    Eigen::Vector3i step;
    Eigen::Vector3d t_max, t_delta;
    for (int a = 0; a < 3; ++a) {
      step[a] = d[a] > 0 ? 1 : (d[a] < 0 ? -1 : 0);
      t_delta[a] = step[a] != 0 ? 1.0 / std::abs(d[a]) : std::numeric_limits<double>::infinity();
      const double boundary = step[a] > 0 ? c[a] + 1 - o[a] : o[a] - c[a];
      t_max[a] = step[a] != 0 ? boundary * t_delta[a] : std::numeric_limits<double>::infinity();
    }
    double t = 0;
    while (t < reach && c != end) {
      if (geometry_.contains(c)) {
        auto& h = hits_[geometry_.indexOf(c)];
        if (h == 0) h = 1;
      }
      int a = 0;
      if (t_max[1] < t_max[a]) a = 1;
      if (t_max[2] < t_max[a]) a = 2;
      t = t_max[a];
      t_max[a] += t_delta[a];
      c[a] += step[a];
    }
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
