#include "brigade/map/nav_grid.hpp"

#include <algorithm>
#include <cmath>

#include "brigade/core/error.hpp"
#include "brigade/map/distance_field.hpp"

namespace brigade::map {

NavGrid::NavGrid(GridGeometry geometry, std::vector<std::uint8_t> obstacle, const NavGridParams& params)
    : geometry_(geometry), params_(params), obstacle_(obstacle.begin(), obstacle.end()) {
  if (obstacle_.size() != geometry_.cellCount()) throw Error("navigation grid: mask and geometry differ in size");
  std::vector<float> f(obstacle_.size());
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = obstacle_[i] ? 0.0f : std::numeric_limits<float>::infinity();
  squaredDistanceTransform(f, geometry_.size);
  clearance_.resize(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) clearance_[i] = std::sqrt(f[i]);
  blocked_ = obstacle_;
  if (params_.inflation_m > 0) {
    // A hair of slack so that "one cell of inflation" (inflation = resolution) blocks the face neighbours.
    inflation_cells_ = static_cast<float>(params_.inflation_m / geometry_.resolution) + 1e-4f;
    for (std::size_t i = 0; i < f.size(); ++i) blocked_[i] = blocked_[i] || clearance_[i] <= inflation_cells_;
  }
}

std::size_t NavGrid::blockedCount() const { return static_cast<std::size_t>(std::count(blocked_.begin(), blocked_.end(), 1)); }

NavGrid navGridFromVoxels(const VoxelGrid& grid, const NavGridParams& params) {
  std::vector<std::uint8_t> obstacle(grid.cells().size());
  for (std::size_t i = 0; i < obstacle.size(); ++i) {
    const CellState s = grid.cells()[i];
    obstacle[i] = s == CellState::Occupied || (params.unknown_is_obstacle && s == CellState::Unknown);
  }
  return NavGrid(grid.geometry(), std::move(obstacle), params);
}

}  // namespace brigade::map
