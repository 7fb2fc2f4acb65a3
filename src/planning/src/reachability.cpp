#include "brigade/planning/reachability.hpp"

#include "brigade/planning/line_of_sight.hpp"

namespace brigade::planning {

Reachability::Reachability(const map::NavGrid& grid) : grid_(&grid) {
  const auto& geo = grid.geometry();
  const CellMask mask{grid.blockedMask().data(), geo.size};
  label_.assign(geo.cellCount(), kBlocked);
  std::vector<Eigen::Vector3i> moves;
  const bool flat = grid.is2D();
  for (int dz = flat ? 0 : -1; dz <= (flat ? 0 : 1); ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz) moves.emplace_back(dx, dy, dz);
  std::vector<std::uint32_t> stack;
  for (std::size_t i = 0; i < label_.size(); ++i) {
    if (label_[i] != kBlocked || mask.blocked[i]) continue;
    const auto id = static_cast<std::uint32_t>(count_++);
    label_[i] = id;
    stack.assign(1, static_cast<std::uint32_t>(i));
    while (!stack.empty()) {
      const Eigen::Vector3i c = geo.cellAt(stack.back());
      stack.pop_back();
      for (const auto& m : moves) {
        const Eigen::Vector3i n = c + m;
        if (!geo.contains(n)) continue;
        const std::size_t ni = geo.indexOf(n);
        if (label_[ni] != kBlocked || mask.blocked[ni]) continue;
        // Diagonal steps follow the line-of-sight rule, so components match what paths can do.
        if ((m.array() != 0).count() > 1 && !lineOfSight(mask, c, n)) continue;
        label_[ni] = id;
        stack.push_back(static_cast<std::uint32_t>(ni));
      }
    }
  }
}

std::uint32_t Reachability::component(const Eigen::Vector3i& c) const {
  const auto& geo = grid_->geometry();
  return geo.contains(c) ? label_[geo.indexOf(c)] : kBlocked;
}

}  // namespace brigade::planning
