#pragma once
// The grid a planner searches: obstacles (occupied, and unknown when asked), the clearance of
// every cell (exact Euclidean distance to the nearest obstacle) and the cells blocked once
// obstacles are inflated by the robot's radius. 2D grids have one layer (size.z == 1).

#include <cstdint>
#include <limits>
#include <vector>

#include "brigade/core/huge_page_allocator.hpp"
#include "brigade/core/params.hpp"
#include "brigade/map/voxel_grid.hpp"

namespace brigade::map {

struct NavGridParams {
  /// Cells whose centre is this close to an obstacle cell's centre are blocked. Distances are
  /// between centres, so a path keeps about inflation_m minus one cell diagonal off obstacle faces.
  double inflation_m = 0.0;
  bool unknown_is_obstacle = false;  ///< the arena map leaves most free space unknown: free by default
  void visit(ParamVisitor& v) {
    v.value("inflation_m", inflation_m, "robot radius the obstacles grow by [m]", {.min = 0.0, .max = 20.0});
    v.value("unknown_is_obstacle", unknown_is_obstacle, "treat unknown cells as obstacles");
  }
};

class NavGrid {
 public:
  template <class T>
  using Array = std::vector<T, HugePageAllocator<T>>;  ///< planners read these at random
  NavGrid() = default;
  /// From an obstacle mask laid out as `geometry` indexes it.
  NavGrid(GridGeometry geometry, std::vector<std::uint8_t> obstacle, const NavGridParams& params);

  const GridGeometry& geometry() const { return geometry_; }
  const NavGridParams& params() const { return params_; }
  bool is2D() const { return geometry_.size.z() == 1; }
  /// Outside the grid counts as blocked.
  bool blocked(const Eigen::Vector3i& c) const { return !geometry_.contains(c) || blocked_[geometry_.indexOf(c)]; }
  bool obstacle(const Eigen::Vector3i& c) const { return !geometry_.contains(c) || obstacle_[geometry_.indexOf(c)]; }
  /// Metres from the cell centre to the nearest obstacle centre (+inf without obstacles).
  float clearance(const Eigen::Vector3i& c) const {
    return geometry_.contains(c) ? clearance_[geometry_.indexOf(c)] * static_cast<float>(geometry_.resolution) : 0.0f;
  }
  const Array<std::uint8_t>& blockedMask() const { return blocked_; }
  const Array<std::uint8_t>& obstacleMask() const { return obstacle_; }
  /// Clearance of every cell in cells (multiply by the resolution for metres).
  const Array<float>& clearanceCells() const { return clearance_; }
  /// The inflation in cells: clearance at or below it is blocked.
  float inflationCells() const { return inflation_cells_; }
  std::size_t blockedCount() const;

 private:
  GridGeometry geometry_;
  NavGridParams params_;
  Array<std::uint8_t> obstacle_, blocked_;
  Array<float> clearance_;  ///< cells
  float inflation_cells_ = 0.0f;
};

/// A 3D (or, for a slice, 2D) navigation grid from a three-state voxel grid.
NavGrid navGridFromVoxels(const VoxelGrid& grid, const NavGridParams& params);

}  // namespace brigade::map
