#include "brigade/planning/lazy_theta_star.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "brigade/core/clock.hpp"
#include "brigade/core/error.hpp"
#include "brigade/planning/line_of_sight.hpp"

namespace brigade::planning {

namespace {

constexpr std::uint32_t kNoParent = 0xffffffffu;
constexpr float kInf = std::numeric_limits<float>::infinity();

CellMask maskOf(const map::NavGrid& grid, bool obstacles_only) {
  return {obstacles_only ? grid.obstacleMask().data() : grid.blockedMask().data(), grid.geometry().size};
}

bool visibleOn(const CellMask& mask, bool corners, const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  return corners ? walkCornerSegment2D(mask, a, b, [](std::size_t, double) {}) : lineOfSight(mask, a, b);
}

template <class Visit>
bool walkOn(const CellMask& mask, bool corners, const Eigen::Vector3i& a, const Eigen::Vector3i& b, Visit&& visit) {
  return corners ? walkCornerSegment2D(mask, a, b, visit) : walkSegment(mask, a, b, visit);
}

}  // namespace

LazyThetaStar::LazyThetaStar(const map::NavGrid& grid, LazyThetaStarParams params) : grid_(&grid), params_(params) {
  const bool flat = grid.is2D();
  corners_ = params_.vertices == "corners";
  if (corners_ && !flat) throw Error("Lazy Theta*: vertices at cell corners are for 2D grids only");
  nodes_ = grid.geometry();
  if (corners_) nodes_.size += Eigen::Vector3i(1, 1, 0);
  for (int dz = flat ? 0 : -1; dz <= (flat ? 0 : 1); ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy && !dz) continue;
        const Eigen::Vector3i m(dx, dy, dz);
        moves_.push_back(m);
        // The cells a unit move must not squeeze between (the same rule as the line of sight).
        std::vector<Eigen::Vector3i> sides;
        const int nonzero = (dx != 0) + (dy != 0) + (dz != 0);
        if (nonzero >= 2)
          for (int i = 0; i < 3; ++i)
            for (int j = i; j < 3; ++j) {
              Eigen::Vector3i s = Eigen::Vector3i::Zero();
              s[i] = m[i];
              s[j] = m[j];
              if (s != m && s != Eigen::Vector3i::Zero() && std::find(sides.begin(), sides.end(), s) == sides.end()) sides.push_back(s);
            }
        move_sides_.push_back(sides);
      }
  const std::size_t n = nodes_.cellCount();
  g_.assign(n, kInf);
  parent_.assign(n, kNoParent);
  mark_.assign(n, 0);
  if (params_.cost_weight > 0) {
    const std::size_t cells = grid.geometry().cellCount();
    cell_cost_.resize(cells);
    const auto& d = grid.clearances();
    for (std::size_t i = 0; i < cells; ++i)
      cell_cost_[i] = static_cast<float>(std::exp(-params_.cost_decay_per_m * std::max(0.0, static_cast<double>(d[i]) - params_.cost_radius_m)));
  }
}

Eigen::Vector3i LazyThetaStar::cellOf(std::uint32_t i) const { return nodes_.cellAt(i); }

bool LazyThetaStar::vertexUsable(const Eigen::Vector3i& v, bool endpoint) const {
  const CellMask mask = maskOf(*grid_, false);
  if (!corners_) return !mask.isBlocked(v);
  if (!nodes_.contains(v)) return false;
  // A grid point needs a free cell around it, and is no vertex where two blocked cells touch
  // diagonally: a path through it would squeeze between them.
  auto blocked = [&](int dx, int dy) { return mask.isBlocked(v + Eigen::Vector3i(dx, dy, 0)); };
  // (The start and goal may sit there: the robot is where it is.)
  if (!endpoint && ((blocked(-1, -1) && blocked(0, 0)) || (blocked(0, -1) && blocked(-1, 0)))) return false;
  return !(blocked(-1, -1) && blocked(0, 0) && blocked(0, -1) && blocked(-1, 0));
}

bool LazyThetaStar::visible(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const {
  return visibleOn(maskOf(*grid_, false), corners_, a, b);
}

bool LazyThetaStar::moveAllowed(const Eigen::Vector3i& from, std::size_t m) const {
  const Eigen::Vector3i to = from + moves_[m];
  if (corners_) return vertexUsable(to, to == goal_) && visible(from, to);
  const CellMask mask = maskOf(*grid_, false);
  if (mask.isBlocked(to)) return false;
  const auto& sides = move_sides_[m];
  if (sides.size() == 2) return !(mask.isBlocked(from + sides[0]) && mask.isBlocked(from + sides[1]));
  for (const auto& s : sides)
    if (mask.isBlocked(from + s)) return false;
  return true;
}

double LazyThetaStar::distance(std::uint32_t a, std::uint32_t b) const { return (cellOf(a) - cellOf(b)).cast<double>().norm(); }

double LazyThetaStar::linkCost(std::uint32_t from, std::uint32_t to, bool& clear) {
  const double length = distance(from, to);
  if (params_.cost_weight <= 0) {
    clear = true;
    return length;
  }
  double mean = 0;
  clear = walkOn(maskOf(*grid_, false), corners_, cellOf(from), cellOf(to), [&](std::size_t i, double fraction) { mean += cell_cost_[i] * fraction; });
  return length * (1.0 + params_.cost_weight * mean);
}

GridPath LazyThetaStar::plan(const Eigen::Vector3i& start, const Eigen::Vector3i& goal) {
  Stopwatch clock;
  GridPath out;
  out.corners = corners_;
  stats_ = &out.stats;
  const auto& geo = nodes_;
  auto failed = [&](std::string why) {
    out.failure = std::move(why);
    out.stats.ms = clock.seconds() * 1e3;
    return out;
  };
  const char* what = corners_ ? "point" : "cell";
  goal_ = goal;
  if (!vertexUsable(start, true)) return failed(fmt::format("start {} ({}, {}, {}) is blocked or outside the grid", what, start.x(), start.y(), start.z()));
  if (!vertexUsable(goal, true)) return failed(fmt::format("goal {} ({}, {}, {}) is blocked or outside the grid", what, goal.x(), goal.y(), goal.z()));
  if (query_ >= 0xfffffff0u) {
    std::fill(mark_.begin(), mark_.end(), 0);
    query_ = 0;
  }
  query_ += 2;
  const bool cost_mode = params_.cost_weight > 0;
  const double los_cells = params_.max_los_m / geo.resolution;
  const auto s0 = static_cast<std::uint32_t>(geo.indexOf(start)), sg = static_cast<std::uint32_t>(geo.indexOf(goal));
  const Eigen::Vector3d goal_d = goal.cast<double>();
  auto h = [&](const Eigen::Vector3i& c) { return static_cast<float>((c.cast<double>() - goal_d).norm()); };
  // Ties on f go to the deeper node: on open ground that walks straight to the goal.
  auto worse = [](const Open& a, const Open& b) { return a.f > b.f || (a.f == b.f && a.g < b.g); };
  auto push = [&](std::uint32_t i, const Eigen::Vector3i& c) {
    heap_.push_back({g_[i] + h(c), g_[i], i});
    std::push_heap(heap_.begin(), heap_.end(), worse);
  };
  heap_.clear();
  g_[s0] = 0;
  parent_[s0] = s0;
  mark_[s0] = query_;
  push(s0, start);
  bool unused = true;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), worse);
    const Open top = heap_.back();
    heap_.pop_back();
    const std::uint32_t s = top.index;
    if (closed(s) || top.g != g_[s]) continue;  // stale entry
    const Eigen::Vector3i cs = cellOf(s);
    // SetVertex: keep the assumed parent only when it is within LoS and (lazily) visible.
    const std::uint32_t p = parent_[s];
    if (p != s) {
      const Eigen::Vector3i cp = cellOf(p);
      bool reparent = (cp - cs).cast<double>().norm() > los_cells;
      if (!reparent && !cost_mode) {
        ++out.stats.los_checks;
        reparent = !visible(cp, cs);
      }
      if (reparent) {
        float best = kInf;
        std::uint32_t best_parent = kNoParent;
        for (std::size_t m = 0; m < moves_.size(); ++m) {
          if (!moveAllowed(cs, m)) continue;
          const auto n = static_cast<std::uint32_t>(geo.indexOf(cs + moves_[m]));
          if (!closed(n)) continue;
          const float g = g_[n] + static_cast<float>(linkCost(n, s, unused));
          if (g < best) best = g, best_parent = n;
        }
        g_[s] = best;
        parent_[s] = best_parent;
      }
    }
    if (s == sg) {
      for (std::uint32_t i = sg;; i = parent_[i]) {
        out.cells.push_back(cellOf(i));
        if (i == s0) break;
      }
      std::reverse(out.cells.begin(), out.cells.end());
      out.found = true;
      out.cost_cells = g_[sg];
      out.length_cells = pathLengthCells(out.cells);
      out.stats.ms = clock.seconds() * 1e3;
      return out;
    }
    mark_[s] = query_ + 1;
    if (++out.stats.expanded_nodes > params_.max_expansions)
      return failed(fmt::format("no path within {} expansions (max_expansions)", params_.max_expansions));
    const std::uint32_t ps = parent_[s];
    const Eigen::Vector3i cps = cellOf(ps);
    for (std::size_t m = 0; m < moves_.size(); ++m) {
      if (!moveAllowed(cs, m)) continue;
      const Eigen::Vector3i cn = cs + moves_[m];
      const auto n = static_cast<std::uint32_t>(geo.indexOf(cn));
      if (closed(n)) continue;
      if (!seen(n)) {
        g_[n] = kInf;
        parent_[n] = kNoParent;
        mark_[n] = query_;
      }
      // UpdateVertex/ComputeCost: path 2 through the parent of s when within LoS (and, in the
      // cost-aware mode, visible); path 1 through s otherwise.
      float g = kInf;
      std::uint32_t parent = s;
      if (ps != s && (cps - cn).cast<double>().norm() <= los_cells) {
        bool clear = true;
        const double c = linkCost(ps, n, clear);
        if (cost_mode) ++out.stats.los_checks;
        if (clear) g = g_[ps] + static_cast<float>(c), parent = ps;
      }
      if (parent == s) g = g_[s] + static_cast<float>(linkCost(s, n, unused));
      if (g < g_[n]) {
        g_[n] = g;
        parent_[n] = parent;
        push(n, cn);
      }
    }
  }
  return failed(fmt::format("no path: the search ran out of reachable cells after {} expansions", out.stats.expanded_nodes));
}

double pathLengthCells(const std::vector<Eigen::Vector3i>& cells) {
  double length = 0;
  for (std::size_t i = 1; i < cells.size(); ++i) length += (cells[i] - cells[i - 1]).cast<double>().norm();
  return length;
}

bool pathIsValid(const GridPath& path, const map::NavGrid& grid, bool use_obstacles_only) {
  const CellMask mask = maskOf(grid, use_obstacles_only);
  const auto& cells = path.cells;
  if (cells.empty()) return false;
  for (std::size_t i = 1; i < cells.size(); ++i)
    if (!visibleOn(mask, path.corners, cells[i - 1], cells[i])) return false;
  return cells.size() > 1 || visibleOn(mask, path.corners, cells[0], cells[0]);
}

double pathMinClearance(const GridPath& path, const map::NavGrid& grid) {
  const CellMask mask = maskOf(grid, true);
  double best = std::numeric_limits<double>::infinity();
  const auto& d = grid.clearances();
  const auto& cells = path.cells;
  for (std::size_t i = 1; i < cells.size(); ++i)
    walkOn(mask, path.corners, cells[i - 1], cells[i], [&](std::size_t c, double) { best = std::min(best, static_cast<double>(d[c])); });
  if (cells.size() == 1 && !path.corners) best = grid.clearance(cells[0]);
  return best;
}

std::vector<Eigen::Vector3d> pathPoints(const GridPath& path, const map::GridGeometry& geometry) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& c : path.cells)
    out.push_back(path.corners  // grid points of a 2D grid, at the layer's mid-height
                      ? Eigen::Vector3d(geometry.origin + c.cast<double>() * geometry.resolution + Eigen::Vector3d(0, 0, 0.5 * geometry.resolution))
                      : geometry.centerOf(c));
  return out;
}

}  // namespace brigade::planning
