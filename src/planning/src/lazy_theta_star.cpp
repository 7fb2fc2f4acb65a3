#include "brigade/planning/lazy_theta_star.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "brigade/core/clock.hpp"
#include "brigade/core/error.hpp"
#include "brigade/planning/line_of_sight.hpp"

namespace brigade::planning {

namespace {

constexpr std::uint32_t kNoParent = 0xffffffffu;
constexpr float kInf = std::numeric_limits<float>::infinity();

CellMask maskOf(const map::NavGrid& grid, bool obstacles_only) {
  return {obstacles_only ? grid.obstacleMask().data() : grid.blockedMask().data(), grid.geometry().size,
          grid.clearanceCells().data(), obstacles_only ? 0.0f : grid.inflationCells()};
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
  nodes_state_.assign(n, Node{kInf, kNoParent, 0});
  const auto& gs = grid.geometry().size;
  auto offset = [&](const Eigen::Vector3i& d) { return (static_cast<std::int64_t>(d.z()) * gs.y() + d.y()) * gs.x() + d.x(); };
  for (std::size_t m = 0; m < moves_.size(); ++m) {
    move_length_.push_back(moves_[m].cast<double>().norm());
    move_offset_.push_back(offset(moves_[m]));
    std::vector<std::int64_t> sides;
    for (const auto& sd : move_sides_[m]) sides.push_back(offset(sd));
    side_offsets_.push_back(sides);
  }
  if (params_.cost_weight > 0) {
    const std::size_t cells = grid.geometry().cellCount();
    cell_cost_.resize(cells);
    const auto& d = grid.clearanceCells();
    const double res = grid.geometry().resolution;
    for (std::size_t i = 0; i < cells; ++i)
      cell_cost_[i] = static_cast<float>(std::exp(-params_.cost_decay_per_m * std::max(0.0, d[i] * res - params_.cost_radius_m)));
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

double LazyThetaStar::linkCost(const Eigen::Vector3i& from, const Eigen::Vector3i& to, bool& clear) const {
  const double length = (to - from).cast<double>().norm();
  if (params_.cost_weight <= 0) {
    clear = true;
    return length;
  }
  double mean = 0;
  clear = walkOn(maskOf(*grid_, false), corners_, from, to, [&](std::size_t i, double fraction) { mean += cell_cost_[i] * fraction; });
  return length * (1.0 + params_.cost_weight * mean);
}

GridPath LazyThetaStar::plan(const Eigen::Vector3i& start, const Eigen::Vector3i& goal) {
  Stopwatch clock;
  GridPath out;
  out.corners = corners_;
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
    for (auto& n : nodes_state_) n.mark = 0;
    query_ = 0;
  }
  query_ += 2;
  const bool cost_mode = params_.cost_weight > 0;
  // Lazy costs: on cell centres, where a unit move's cost is exact from its two cells.
  const bool lazy_cost = cost_mode && !corners_ && params_.cost_evaluation == "lazy";
  // A unit move runs half in each of its two cells (it only touches the others at an edge or corner).
  auto unitCost = [&](std::uint32_t a, std::uint32_t b, std::size_t m) {
    return static_cast<float>(move_length_[m] * (1.0 + params_.cost_weight * 0.5 * (cell_cost_[a] + cell_cost_[b])));
  };
  const double los_cells = params_.max_los_m / geo.resolution;
  // Squared, in integers: no square root per neighbour (an infinite LoS always holds).
  const bool los_limited = std::isfinite(los_cells);
  const std::int64_t los_sq = los_limited ? static_cast<std::int64_t>(std::floor(los_cells * los_cells)) : 0;
  auto withinLos = [&](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    if (!los_limited) return true;
    const Eigen::Matrix<std::int64_t, 3, 1> d = (a - b).cast<std::int64_t>();
    return d.squaredNorm() <= los_sq;
  };
  const auto s0 = static_cast<std::uint32_t>(geo.indexOf(start)), sg = static_cast<std::uint32_t>(geo.indexOf(goal));
  const Eigen::Vector3d goal_d = goal.cast<double>();
  auto h = [&](const Eigen::Vector3i& c) { return static_cast<float>((c.cast<double>() - goal_d).norm()); };
  // Ties on f go to the deeper node: on open ground that walks straight to the goal.
  auto bits = [](float v) {
    std::uint32_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  };
  auto push = [&](std::uint32_t i, const Eigen::Vector3i& c) {
    const float g = nodes_state_[i].g;
    open_.push({(std::uint64_t{bits(g + h(c))} << 32) | (0xffffffffu - bits(g)), i});
  };
  const CellMask mask = maskOf(*grid_, false);
  const Eigen::Vector3i& size = geo.size;
  // Cells at least one away from the border: moves need no bounds checks there (centre mode).
  auto interior = [&](const Eigen::Vector3i& c) {
    return !corners_ && c.x() > 0 && c.y() > 0 && c.x() + 1 < size.x() && c.y() + 1 < size.y() &&
           (size.z() == 1 || (c.z() > 0 && c.z() + 1 < size.z()));
  };
  auto allowedFrom = [&](const Eigen::Vector3i& c, std::size_t ci, bool inside, std::size_t m) {
    if (!inside) return moveAllowed(c, m);
    if (mask.blocked[ci + move_offset_[m]]) return false;
    const auto& sides = side_offsets_[m];
    if (sides.size() == 2) return !(mask.blocked[ci + sides[0]] && mask.blocked[ci + sides[1]]);
    for (auto o : sides)
      if (mask.blocked[ci + o]) return false;
    return true;
  };
  open_.clear();
  nodes_state_[s0] = Node{0.0f, s0, query_};
  push(s0, start);
  bool unused = true;
  while (!open_.empty()) {
    const OpenList::Entry top = open_.pop();
    const std::uint32_t s = top.index;
    Node& ns = nodes_state_[s];
    if (ns.mark == query_ + 1 || (0xffffffffu - static_cast<std::uint32_t>(top.key)) != bits(ns.g)) continue;  // closed, or stale
    const Eigen::Vector3i cs = cellOf(s);
    const bool inside = interior(cs);
    // SetVertex: keep the assumed parent only when it is within LoS and (lazily) visible.
    if (ns.parent != s) {
      const Eigen::Vector3i cp = cellOf(ns.parent);
      bool reparent = !withinLos(cp, cs);
      if (!reparent && !cost_mode) {
        ++out.stats.los_checks;
        reparent = !visible(cp, cs);
      }
      if (!reparent && lazy_cost) {
        // The parent link's cost was an estimate: walk it once now, for its line of sight and its
        // exact cost, and keep it only if no closed neighbour offers a cheaper way in.
        bool clear = true;
        ++out.stats.los_checks;
        const double exact = linkCost(cp, cs, clear);
        if (!clear) {
          reparent = true;
        } else {
          float best = nodes_state_[ns.parent].g + static_cast<float>(exact);
          std::uint32_t best_parent = ns.parent;
          for (std::size_t m = 0; m < moves_.size(); ++m) {
            if (!allowedFrom(cs, s, inside, m)) continue;
            const auto n = static_cast<std::uint32_t>(static_cast<std::int64_t>(s) + move_offset_[m]);
            if (!closed(n)) continue;
            const float g = nodes_state_[n].g + unitCost(n, s, m);
            if (g < best) best = g, best_parent = n;
          }
          ns.g = best;
          ns.parent = best_parent;
        }
      }
      if (reparent) {
        float best = kInf;
        std::uint32_t best_parent = kNoParent;
        for (std::size_t m = 0; m < moves_.size(); ++m) {
          if (!allowedFrom(cs, s, inside, m)) continue;
          const Eigen::Vector3i cn = cs + moves_[m];
          const auto n = static_cast<std::uint32_t>(geo.indexOf(cn));
          if (!closed(n)) continue;
          const float g = nodes_state_[n].g + (lazy_cost ? unitCost(n, s, m) : static_cast<float>(cost_mode ? linkCost(cn, cs, unused) : move_length_[m]));
          if (g < best) best = g, best_parent = n;
        }
        ns.g = best;
        ns.parent = best_parent;
      }
    }
    if (s == sg) {
      for (std::uint32_t i = sg;; i = nodes_state_[i].parent) {
        out.cells.push_back(cellOf(i));
        if (i == s0) break;
      }
      std::reverse(out.cells.begin(), out.cells.end());
      out.found = true;
      out.cost_cells = ns.g;
      out.length_cells = pathLengthCells(out.cells);
      out.stats.ms = clock.seconds() * 1e3;
      return out;
    }
    ns.mark = query_ + 1;
    if (++out.stats.expanded_nodes > params_.max_expansions)
      return failed(fmt::format("no path within {} expansions (max_expansions)", params_.max_expansions));
    const std::uint32_t ps = ns.parent;
    const Eigen::Vector3i cps = cellOf(ps);
    const float g_s = ns.g, g_ps = nodes_state_[ps].g;
    for (std::size_t m = 0; m < moves_.size(); ++m) {
      if (!allowedFrom(cs, s, inside, m)) continue;
      const Eigen::Vector3i cn = cs + moves_[m];
      // (move_offset_ is in cells; corner vertices index the larger grid of points)
      const std::uint32_t ni = corners_ ? static_cast<std::uint32_t>(geo.indexOf(cn)) : static_cast<std::uint32_t>(static_cast<std::int64_t>(s) + move_offset_[m]);
      Node& nn = nodes_state_[ni];
      if (nn.mark == query_ + 1) continue;
      if (nn.mark != query_) nn = Node{kInf, kNoParent, query_};
      // UpdateVertex/ComputeCost: path 2 through the parent of s when within LoS (and, in the
      // cost-aware mode, visible); path 1 through s otherwise.
      float g = kInf;
      std::uint32_t parent = s;
      if (ps != s && withinLos(cps, cn)) {
        if (lazy_cost) {
          // An estimate from the end cells; checked when `n` is expanded.
          const double length = (cps - cn).cast<double>().norm();
          g = g_ps + static_cast<float>(length * (1.0 + params_.cost_weight * 0.5 * (cell_cost_[ps] + cell_cost_[ni])));
          parent = ps;
        } else {
          bool clear = true;
          const double c = linkCost(cps, cn, clear);
          if (cost_mode) ++out.stats.los_checks;
          if (clear) g = g_ps + static_cast<float>(c), parent = ps;
        }
      }
      if (parent == s) g = g_s + (lazy_cost ? unitCost(s, ni, m) : static_cast<float>(cost_mode ? linkCost(cs, cn, unused) : move_length_[m]));
      if (g < nn.g) {
        nn.g = g;
        nn.parent = parent;
        push(ni, cn);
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
  const auto& d = grid.clearanceCells();
  const double res = grid.geometry().resolution;
  const auto& cells = path.cells;
  for (std::size_t i = 1; i < cells.size(); ++i)
    walkOn(mask, path.corners, cells[i - 1], cells[i], [&](std::size_t c, double) { best = std::min(best, d[c] * res); });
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
