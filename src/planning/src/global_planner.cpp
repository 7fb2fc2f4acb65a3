#include "brigade/planning/global_planner.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace brigade::planning {

namespace {
LazyThetaStarParams onCentres(LazyThetaStarParams p) {
  p.vertices = "centres";  // world paths join cell centres
  return p;
}
}  // namespace

GlobalPlanner::GlobalPlanner(const map::NavGrid& grid, GlobalPlannerParams params)
    : grid_(&grid), params_(params), search_(grid, onCentres(params.search)) {}

bool nearestFreeCell(const map::NavGrid& grid, const Eigen::Vector3d& p, double radius_m, Eigen::Vector3i& cell, bool& moved) {
  const auto& geo = grid.geometry();
  Eigen::Vector3d q = p;
  if (grid.is2D()) q.z() = geo.origin.z() + 0.5 * geo.resolution;
  const Eigen::Vector3i c = geo.cellOf(q);
  moved = false;
  if (geo.contains(c) && !grid.blocked(c)) {
    cell = c;
    return true;
  }
  const int r = static_cast<int>(std::ceil(radius_m / geo.resolution));
  const int rz = grid.is2D() ? 0 : r;
  double best = std::numeric_limits<double>::infinity();
  for (int dz = -rz; dz <= rz; ++dz)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
        if (!geo.contains(n) || grid.blocked(n)) continue;
        const double d = (geo.centerOf(n) - q).norm();
        // Ties go to the lowest index, so the choice does not depend on loop details.
        if (d <= radius_m && d < best) best = d, cell = n;
      }
  moved = std::isfinite(best);
  return moved;
}

PlannedPath GlobalPlanner::plan(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  PlannedPath out;
  const auto& geo = grid_->geometry();
  Eigen::Vector3i s, g;
  auto describe = [](const Eigen::Vector3d& p) { return fmt::format("({:.2f}, {:.2f}, {:.2f})", p.x(), p.y(), p.z()); };
  // A start outside the map: from the nearest point half a cell inside it, flown straight to first
  // (the map's edge is the arena's, open air; nothing else would bring the robot back).
  Eigen::Vector3d inside = from;
  {
    const Eigen::Vector3d lo = geo.origin + Eigen::Vector3d::Constant(0.5 * geo.resolution);
    const Eigen::Vector3d hi = geo.maxCorner() - Eigen::Vector3d::Constant(0.5 * geo.resolution);
    for (int i = 0; i < (grid_->is2D() ? 2 : 3); ++i) inside[i] = std::clamp(from[i], lo[i], hi[i]);
    if ((inside - from).norm() > params_.return_from_outside_m) inside = from;
  }
  const bool outside = !(inside - from).isZero(0.0);
  if (!nearestFreeCell(*grid_, inside, params_.snap_radius_m, s, out.start_snapped)) {
    out.failure = fmt::format("start {} is {} and no free cell lies within {} m", describe(from),
                              geo.contains(from) ? "inside an (inflated) obstacle" : "outside the map", params_.snap_radius_m);
    return out;
  }
  if (!nearestFreeCell(*grid_, to, params_.snap_radius_m, g, out.goal_snapped)) {
    out.failure = fmt::format("goal {} is {} and no free cell lies within {} m", describe(to),
                              geo.contains(to) ? "inside an (inflated) obstacle" : "outside the map", params_.snap_radius_m);
    return out;
  }
  if (params_.check_reachability) {
    if (!reachability_) reachability_ = std::make_unique<Reachability>(*grid_);
    if (!reachability_->connected(s, g)) {
      out.failure = fmt::format("no path: the goal {} lies in a free region the start {} cannot reach (of {} separate regions)",
                                describe(geo.centerOf(g)), describe(geo.centerOf(s)), reachability_->componentCount());
      return out;
    }
  }
  out.grid_path = search_.plan(s, g);
  out.stats = out.grid_path.stats;
  if (!out.grid_path.found) {
    out.failure = out.grid_path.failure;
    return out;
  }
  out.found = true;
  out.points = pathPoints(out.grid_path, geo);
  if (grid_->is2D())
    for (auto& p : out.points) p.z() = from.z();
  out.start = out.points.front();
  out.goal = out.points.back();
  out.length_m = out.grid_path.length_cells * geo.resolution;
  if (outside) {
    out.length_m += (out.points.front() - from).norm();
    out.points.insert(out.points.begin(), from);
    out.start_snapped = true;
  }
  out.min_clearance_m = pathMinClearance(out.grid_path, *grid_);
  return out;
}

}  // namespace brigade::planning
