#pragma once
// Which free cells can reach which: connected components of the inflated grid under the planner's
// own unit moves (26- or 8-connected, with the corner rule of line_of_sight.hpp), so that a goal
// sealed off from the start fails at once instead of after searching millions of cells.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "brigade/map/nav_grid.hpp"

namespace brigade::planning {

class Reachability {
 public:
  /// Labels every free cell (one pass over the grid; about a second for the 8.4 M-cell arena).
  explicit Reachability(const map::NavGrid& grid);
  static constexpr std::uint32_t kBlocked = 0xffffffffu;
  /// The component of a cell, kBlocked for blocked or outside cells.
  std::uint32_t component(const Eigen::Vector3i& c) const;
  bool connected(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const {
    const auto ca = component(a);
    return ca != kBlocked && ca == component(b);
  }
  std::size_t componentCount() const { return count_; }

 private:
  const map::NavGrid* grid_;
  std::vector<std::uint32_t> label_;
  std::size_t count_ = 0;
};

}  // namespace brigade::planning
