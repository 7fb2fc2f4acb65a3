#pragma once
// Map building from registered clouds (DESIGN.md: map): scans already in the map frame, with the
// sensor's position, become an occupancy grid (occupied where points fall, free along the rays
// to them, as OctoMap's ray insertion does, with an occupied cell never cleared) and a voxelised
// point cloud (one centroid per voxel).

#include <cstdint>
#include <filesystem>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "brigade/map/voxel_grid.hpp"

namespace brigade::map {

struct MapBuilderParams {
  double resolution_m = 0.2;      ///< occupancy cells (the planners' and localization's)
  double point_voxel_m = 0.1;     ///< the point cloud's voxel
  double max_free_range_m = 40.0; ///< rays longer than this clear only their first part
};

class MapBuilder {
 public:
  /// The grid covers [min, max]; points outside are dropped.
  MapBuilder(const Eigen::Vector3d& min, const Eigen::Vector3d& max, MapBuilderParams params = {});

  /// Marks the cells of `points` occupied and adds them to the point cloud.
  void addPoints(const std::vector<Eigen::Vector3f>& points);
  /// Clears the cells the rays from `origin` to each point cross (not the end cell).
  void addRays(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3f>& points);

  /// Occupied wins over free: a cell any point fell in stays occupied.
  VoxelGrid grid() const;
  /// One point per voxel: the centroid of the points added in it.
  std::vector<Eigen::Vector3f> points() const;
  /// OctoMap binary tree at `resolution_m` with occupied and free cells.
  void writeOctomap(const std::filesystem::path& path) const;

 private:
  MapBuilderParams params_;
  GridGeometry geometry_;
  std::vector<std::uint8_t> hits_;   // 0 unknown, 1 free, 2 occupied
  struct Centroid {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::uint32_t count = 0;
  };
  std::unordered_map<std::uint64_t, Centroid> voxels_;
};

}  // namespace brigade::map
