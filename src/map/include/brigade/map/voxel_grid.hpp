#pragma once
// A dense 3D occupancy grid with three states per cell (a byte each): unknown, free, occupied.
// The arena map leaves most of its free space unknown, and planners choose how to treat it.

#include <cstdint>
#include <vector>

#include "brigade/io/octomap_io.hpp"
#include "brigade/map/grid_geometry.hpp"

namespace brigade::map {

enum class CellState : std::uint8_t { Unknown = 0, Free = 1, Occupied = 2 };

class VoxelGrid {
 public:
  VoxelGrid() = default;
  explicit VoxelGrid(GridGeometry geometry, CellState fill = CellState::Unknown);

  const GridGeometry& geometry() const { return geometry_; }
  CellState at(const Eigen::Vector3i& c) const { return cells_[geometry_.indexOf(c)]; }
  void set(const Eigen::Vector3i& c, CellState s) { cells_[geometry_.indexOf(c)] = s; }
  /// Outside the grid counts as unknown.
  CellState atWorld(const Eigen::Vector3d& p) const {
    const auto c = geometry_.cellOf(p);
    return geometry_.contains(c) ? at(c) : CellState::Unknown;
  }
  bool occupied(const Eigen::Vector3i& c) const { return at(c) == CellState::Occupied; }
  const std::vector<CellState>& cells() const { return cells_; }
  std::size_t count(CellState s) const;

 private:
  GridGeometry geometry_;
  std::vector<CellState> cells_;
};

/// Expands an OctoMap's leaves (pruned leaves become all their cells) into a grid covering every
/// known leaf, grown by `padding` metres on each side. Occupied wins where leaves overlap.
VoxelGrid voxelGridFromOctomap(const io::OctomapLeaves& leaves, double padding = 0.0);

/// The same space at a coarser `resolution` (a multiple of the grid's): a coarse cell is occupied
/// when any fine cell in it is, free when none is occupied and one is free, unknown otherwise.
VoxelGrid resampleVoxelGrid(const VoxelGrid& grid, double resolution);

/// A 2D occupancy grid (the z size of its geometry is 1).
using OccupancyGrid2D = VoxelGrid;

/// The horizontal slice of cells whose centres lie in [z_min, z_max]: a column is occupied when
/// any of its cells is, free when all known ones are free and at least one is known, unknown
/// otherwise. Used for the UGV's 2D planner on a floor.
OccupancyGrid2D sliceBetween(const VoxelGrid& grid, double z_min, double z_max);

}  // namespace brigade::map
