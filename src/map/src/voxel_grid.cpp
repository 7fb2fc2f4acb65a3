#include "brigade/map/voxel_grid.hpp"

#include <algorithm>
#include <cmath>

#include "brigade/core/error.hpp"

namespace brigade::map {

GridGeometry GridGeometry::covering(const Eigen::Vector3d& min, const Eigen::Vector3d& max,
                                    double resolution) {
  if (!(resolution > 0) || !min.allFinite() || !max.allFinite() || (max.array() < min.array()).any()) {
    throw Error("a grid needs a positive resolution and finite bounds with max >= min");
  }
  GridGeometry g;
  g.resolution = resolution;
  for (int k = 0; k < 3; ++k) {
    // Tolerate rounding so that a bound on a cell boundary stays on it.
    const double lo = std::floor(min[k] / resolution + 1e-9);
    const double hi = std::ceil(max[k] / resolution - 1e-9);
    g.origin[k] = lo * resolution;
    g.size[k] = std::max(1, static_cast<int>(hi - lo));
  }
  if (static_cast<double>(g.size.x()) * g.size.y() * g.size.z() > 4e9) {
    throw Error("the grid would have more than 4e9 cells: raise the resolution or shrink the bounds");
  }
  return g;
}

VoxelGrid::VoxelGrid(GridGeometry geometry, CellState fill)
    : geometry_(geometry), cells_(geometry.cellCount(), fill) {}

std::size_t VoxelGrid::count(CellState s) const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), s));
}

VoxelGrid voxelGridFromOctomap(const io::OctomapLeaves& leaves, double padding) {
  if (leaves.occupied.empty() && leaves.free.empty()) throw Error("the map is empty: it has no known cells");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto* list : {&leaves.occupied, &leaves.free}) {
    for (const auto& l : *list) {
      lo = lo.cwiseMin(l.center - Eigen::Vector3d::Constant(l.size / 2));
      hi = hi.cwiseMax(l.center + Eigen::Vector3d::Constant(l.size / 2));
    }
  }
  const double res = leaves.resolution;
  VoxelGrid grid(GridGeometry::covering(lo - Eigen::Vector3d::Constant(padding),
                                        hi + Eigen::Vector3d::Constant(padding), res));
  const auto& g = grid.geometry();
  auto paint = [&](const io::OctomapLeaf& l, CellState s) {
    const int n = std::max(1, static_cast<int>(std::lround(l.size / res)));
    const Eigen::Vector3i first = g.cellOf(l.center - Eigen::Vector3d::Constant(l.size / 2 - res / 2));
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const Eigen::Vector3i c = first + Eigen::Vector3i(x, y, z);
          if (!g.contains(c)) continue;
          if (s == CellState::Free && grid.at(c) == CellState::Occupied) continue;
          grid.set(c, s);
        }
  };
  for (const auto& l : leaves.free) paint(l, CellState::Free);
  for (const auto& l : leaves.occupied) paint(l, CellState::Occupied);
  return grid;
}

OccupancyGrid2D sliceBetween(const VoxelGrid& grid, double z_min, double z_max) {
  const auto& g = grid.geometry();
  if (!(z_max >= z_min)) throw Error("a slice needs z_max >= z_min");
  GridGeometry flat = g;
  flat.size.z() = 1;
  flat.origin.z() = z_min;
  OccupancyGrid2D out(flat);
  const int k0 = std::max(0, static_cast<int>(std::ceil((z_min - g.origin.z()) / g.resolution - 0.5)));
  const int k1 = std::min(g.size.z() - 1, static_cast<int>(std::floor((z_max - g.origin.z()) / g.resolution - 0.5)));
  for (int y = 0; y < g.size.y(); ++y) {
    for (int x = 0; x < g.size.x(); ++x) {
      CellState s = CellState::Unknown;
      for (int z = k0; z <= k1; ++z) {
        const CellState c = grid.at({x, y, z});
        if (c == CellState::Occupied) {
          s = CellState::Occupied;
          break;
        }
        if (c == CellState::Free) s = CellState::Free;
      }
      out.set({x, y, 0}, s);
    }
  }
  return out;
}

}  // namespace brigade::map

namespace brigade::map {

VoxelGrid resampleVoxelGrid(const VoxelGrid& grid, double resolution) {
  const auto& fine = grid.geometry();
  const double ratio = resolution / fine.resolution;
  const int k = static_cast<int>(std::lround(ratio));
  if (k < 1 || std::abs(ratio - k) > 1e-6)
    throw Error(fmt::format("cannot resample a {} m grid to {} m: the new resolution must be a whole multiple", fine.resolution, resolution));
  if (k == 1) return grid;
  GridGeometry coarse;
  coarse.origin = fine.origin;
  coarse.resolution = resolution;
  coarse.size = (fine.size.array() + k - 1) / k;
  VoxelGrid out(coarse, CellState::Unknown);
  for (int z = 0; z < fine.size.z(); ++z)
    for (int y = 0; y < fine.size.y(); ++y)
      for (int x = 0; x < fine.size.x(); ++x) {
        const CellState s = grid.at({x, y, z});
        if (s == CellState::Unknown) continue;
        const Eigen::Vector3i c(x / k, y / k, z / k);
        if (static_cast<int>(s) > static_cast<int>(out.at(c))) out.set(c, s);
      }
  return out;
}

}  // namespace brigade::map
