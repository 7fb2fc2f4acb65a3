#pragma once
// A small asymmetric room (0.1 m cells) and a ray-marched 16-ring LIDAR for the filter's tests.

#include <cmath>

#include "brigade/core/angles.hpp"
#include "brigade/map/voxel_grid.hpp"
#include "brigade/msgs/sensors.hpp"

namespace brigade::localization::test {

inline void fillBox(map::VoxelGrid& g, Eigen::Vector3d lo, Eigen::Vector3d hi) {
  const auto& geo = g.geometry();
  for (int z = 0; z < geo.size.z(); ++z)
    for (int y = 0; y < geo.size.y(); ++y)
      for (int x = 0; x < geo.size.x(); ++x) {
        const Eigen::Vector3d c = geo.centerOf({x, y, z});
        if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) g.set({x, y, z}, map::CellState::Occupied);
      }
}

/// 12 x 9 m, 4 m high, floor top at z = 0, a slab (top z = 2) over x > 8, pillars and an L-shaped
/// inner wall so that no pose is mirrored by another. Free inside, unknown outside.
inline map::VoxelGrid room() {
  map::GridGeometry g;
  g.resolution = 0.1;
  g.origin = {-0.5, -0.5, -0.1};
  g.size = {130, 100, 46};
  map::VoxelGrid grid(g, map::CellState::Unknown);
  // Free interior first, then the structure over it.
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x) {
        const Eigen::Vector3d c = g.centerOf({x, y, z});
        if (c.x() > 0 && c.x() < 12 && c.y() > 0 && c.y() < 9 && c.z() > 0 && c.z() < 4) grid.set({x, y, z}, map::CellState::Free);
      }
  fillBox(grid, {-0.2, -0.2, -0.1}, {12.2, 9.2, 0.0});   // floor
  fillBox(grid, {-0.2, -0.2, 0.0}, {0.0, 9.2, 4.0});     // walls
  fillBox(grid, {12.0, -0.2, 0.0}, {12.2, 9.2, 4.0});
  fillBox(grid, {-0.2, -0.2, 0.0}, {12.2, 0.0, 4.0});
  fillBox(grid, {-0.2, 9.0, 0.0}, {12.2, 9.2, 4.0});
  fillBox(grid, {8.0, 0.0, 1.9}, {12.0, 9.0, 2.0});      // slab
  fillBox(grid, {3.0, 2.0, 0.0}, {3.4, 2.4, 4.0});       // pillars
  fillBox(grid, {6.0, 6.5, 0.0}, {6.6, 6.9, 4.0});
  fillBox(grid, {4.5, 4.0, 0.0}, {7.0, 4.2, 1.8});       // L-shaped low wall
  fillBox(grid, {4.5, 4.0, 0.0}, {4.7, 6.0, 1.8});
  fillBox(grid, {1.0, 7.0, 0.0}, {2.0, 8.0, 1.0});       // a box
  return grid;
}

/// Ray-marched scan from `pose` (yaw only): 16 rings over +-16.6 deg, `columns` azimuths,
/// points in the robot frame, frame_id "base_link".
inline msgs::PointCloud scanFrom(const map::VoxelGrid& grid, double x, double y, double z, double yaw,
                                 int columns = 256, double max_range = 20.0) {
  msgs::PointCloud cloud;
  cloud.header.frame_id = "base_link";
  const double step = 0.02;
  const Eigen::Vector3d origin(x, y, z);
  for (int ring = 0; ring < 16; ++ring) {
    const double el = (-16.6 + ring * (33.2 / 15.0)) * kPi / 180.0;
    for (int col = 0; col < columns; ++col) {
      const double az = 2 * kPi * col / columns;
      const Eigen::Vector3d dir_robot(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Eigen::Vector3d dir = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * dir_robot;
      for (double r = 0.3; r < max_range; r += step) {
        if (grid.atWorld(origin + r * dir) == map::CellState::Occupied) {
          cloud.points.push_back((r * dir_robot).cast<float>());
          break;
        }
      }
    }
  }
  return cloud;
}

}  // namespace brigade::localization::test
