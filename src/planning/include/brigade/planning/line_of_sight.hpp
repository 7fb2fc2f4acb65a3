#pragma once
// Exact line of sight between two cell centres: a supercover walk (Amanatides-Woo) whose crossing
// times are compared in integers, so a line through a grid corner or edge is recognised as such.
//
// The corner rule. A segment is clear when it enters no blocked cell. It may touch blocked cells
// on their boundary (any-angle paths bend around obstacle corners), except that it may not squeeze
// between two blocked cells that touch diagonally: at a 2D corner (or a 3D edge) it passes, both
// side cells blocked is a wall. Where a 3D segment goes exactly through a grid vertex, every one of
// the six cells around that vertex must be free (a conservative reading). Moving AI's 8-connected
// "no corner cutting" is stricter (one blocked side cell already forbids a diagonal step), so our
// paths may be shorter than its octile optimum around corners.

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <limits>

#include <Eigen/Core>

namespace brigade::planning {

/// A blocked mask with its grid size (x fastest). Outside counts as blocked. With `clearance`
/// (distance to the nearest obstacle, in cells) a walk far from obstacles skips ahead: every cell
/// within clearance - blocked_within - 2 of the current one is free, and so are its neighbours.
struct CellMask {
  const std::uint8_t* blocked = nullptr;
  Eigen::Vector3i size = Eigen::Vector3i::Zero();
  const float* clearance = nullptr;  ///< cells, or null
  float blocked_within = 0.0f;       ///< cells: clearance at or below this is blocked (the inflation)
  bool contains(const Eigen::Vector3i& c) const {
    return c.x() >= 0 && c.y() >= 0 && c.z() >= 0 && c.x() < size.x() && c.y() < size.y() && c.z() < size.z();
  }
  std::size_t indexOf(const Eigen::Vector3i& c) const {
    return (static_cast<std::size_t>(c.z()) * size.y() + c.y()) * size.x() + c.x();
  }
  bool isBlocked(const Eigen::Vector3i& c) const { return !contains(c) || blocked[indexOf(c)]; }
};

/// Walks the segment from the centre of `a` to the centre of `b`, calling `visit(cell_index,
/// fraction)` for each cell it runs through with the fraction of the segment inside it. Returns
/// false (stopping early) when the corner rule above blocks it.
template <bool kSkipFreeSpace = false, class Visit>
bool walkSegment(const CellMask& mask, const Eigen::Vector3i& a, const Eigen::Vector3i& b, Visit&& visit) {
  // Both ends inside the grid means every cell passed (and every side cell tested) lies in the
  // box they span: no bounds checks below.
  if (mask.isBlocked(a) || mask.isBlocked(b)) return false;
  const Eigen::Vector3i d = b - a;
  const Eigen::Vector3i n = d.cwiseAbs();
  const std::int64_t stride[3] = {1, mask.size.x(), static_cast<std::int64_t>(mask.size.x()) * mask.size.y()};
  std::int64_t move[3];
  for (int i = 0; i < 3; ++i) move[i] = d[i] >= 0 ? stride[i] : -stride[i];
  // The k-th crossing on axis i happens at t = (2k + 1) / (2 n_i), in units of 1 / total: exact.
  const std::int64_t total = 2LL * std::max(1, n.x()) * std::max(1, n.y()) * std::max(1, n.z());
  constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
  std::int64_t u[3], next[3];
  int left[3];
  for (int i = 0; i < 3; ++i) {
    u[i] = n[i] ? total / (2LL * n[i]) : 0;
    next[i] = n[i] ? u[i] : kNever;
    left[i] = n[i];
  }
  const std::int64_t start_index = static_cast<std::int64_t>(mask.indexOf(a));
  std::int64_t idx = start_index;
  std::int64_t t_prev = 0;
  [[maybe_unused]] const int steps_total = n.x() + n.y() + n.z();
  [[maybe_unused]] int since_check = 4;
  while (left[0] + left[1] + left[2] > 0) {
    if constexpr (kSkipFreeSpace) {
      // Far from obstacles: jump over the next `m` face crossings at once (each moves the cell by
      // one along an axis, so the cells passed stay within m of this one).
      if (mask.clearance && ++since_check >= 4) {
        since_check = 0;
        const float room = mask.clearance[idx] - mask.blocked_within - 2.0f;
        const int m = room > 4.0f ? static_cast<int>(room) - 3 : 0;  // minus 3: ties on three axes
        const std::int64_t advance = m > 0 ? (total * m) / steps_total : 0;
        if (advance > 0) {  // (short segments can round to no advance: walk them exactly)
          const std::int64_t jump = t_prev + advance;
          if (jump >= total) return true;  // the rest of the segment is in free space
          idx = start_index;
          for (int i = 0; i < 3; ++i) {
            if (n[i] == 0) continue;
            // Crossings of axis i before `jump`: k with (2k + 1) u < jump.
            const std::int64_t before = jump > u[i] ? (jump - u[i] + 2 * u[i] - 1) / (2 * u[i]) : 0;
            const int k = static_cast<int>(std::min<std::int64_t>(before, n[i]));
            idx += move[i] * k;
            left[i] = n[i] - k;
            next[i] = left[i] > 0 ? (2LL * k + 1) * u[i] : kNever;
          }
          t_prev = jump;
          since_check = 4;  // look again right away
          continue;
        }
      }
    }
    const std::int64_t t = std::min(next[0], std::min(next[1], next[2]));
    const bool cx = next[0] == t, cy = next[1] == t, cz = next[2] == t;
    visit(static_cast<std::size_t>(idx), static_cast<double>(t - t_prev) / static_cast<double>(total));
    t_prev = t;
    const int ties = cx + cy + cz;
    if (ties == 2) {
      // Through an edge (a 2D corner): squeezing between the two diagonal side cells is a wall.
      const std::int64_t s0 = cx ? move[0] : move[1], s1 = cz ? move[2] : move[1];
      if (mask.blocked[idx + s0] && mask.blocked[idx + s1]) return false;
    } else if (ties == 3) {
      // Through a vertex: all six neighbours around it must be free.
      const std::int64_t mx = move[0], my = move[1], mz = move[2];
      for (std::int64_t o : {mx, my, mz, mx + my, mx + mz, my + mz})
        if (mask.blocked[idx + o]) return false;
    }
    if (cx) idx += move[0], next[0] = --left[0] > 0 ? next[0] + 2 * u[0] : kNever;
    if (cy) idx += move[1], next[1] = --left[1] > 0 ? next[1] + 2 * u[1] : kNever;
    if (cz) idx += move[2], next[2] = --left[2] > 0 ? next[2] + 2 * u[2] : kNever;
    if (mask.blocked[idx]) return false;
  }
  visit(static_cast<std::size_t>(idx), static_cast<double>(total - t_prev) / static_cast<double>(total));
  return true;
}

inline bool lineOfSight(const CellMask& mask, const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  return walkSegment<true>(mask, a, b, [](std::size_t, double) {});
}

/// The same rule for a 2D segment between grid points (cell corners: point (x, y) is the corner
/// shared by cells (x-1..x, y-1..y)), as Theta* on corners uses: the segment may not enter a
/// blocked cell, may run along a grid line only beside at least one free cell, and may not pass
/// through a grid point between two diagonally touching blocked cells (whether it crosses the
/// point diagonally or runs through it along the grid line). `visit` gets each cell
/// the segment runs through (for a segment along a grid line: the free one beside it, or the
/// lower-index one when both are free) with its fraction.
template <class Visit>
bool walkCornerSegment2D(const CellMask& mask, const Eigen::Vector3i& a, const Eigen::Vector3i& b, Visit&& visit) {
  const int dx = b.x() - a.x(), dy = b.y() - a.y();
  const int nx = std::abs(dx), ny = std::abs(dy);
  auto blocked = [&](int x, int y) { return mask.isBlocked(Eigen::Vector3i(x, y, 0)); };
  if (nx == 0 && ny == 0) return !(blocked(a.x() - 1, a.y() - 1) && blocked(a.x(), a.y() - 1) && blocked(a.x() - 1, a.y()) && blocked(a.x(), a.y()));
  if (nx == 0 || ny == 0) {
    // Along a grid line: each unit piece lies between two cells.
    const int n = nx + ny, sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0), sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
    bool prev0 = false, prev1 = false;
    for (int k = 0; k < n; ++k) {
      const int x = a.x() + sx * k, y = a.y() + sy * k;
      // Cells on the two sides of the piece from (x, y) to (x + sx, y + sy).
      Eigen::Vector3i c0, c1;
      if (sx != 0) c0 = {std::min(x, x + sx), y - 1, 0}, c1 = {std::min(x, x + sx), y, 0};
      else c0 = {x - 1, std::min(y, y + sy), 0}, c1 = {x, std::min(y, y + sy), 0};
      const bool b0 = mask.isBlocked(c0), b1 = mask.isBlocked(c1);
      if (b0 && b1) return false;
      // At the grid point between two pieces, blocked cells on opposite sides touch diagonally.
      if (k > 0 && ((prev0 && b1) || (prev1 && b0))) return false;
      prev0 = b0;
      prev1 = b1;
      const Eigen::Vector3i& c = b0 ? c1 : c0;
      if (mask.contains(c)) visit(mask.indexOf(c), 1.0 / n);
    }
    return true;
  }
  // Events: crossings of x = integer at t = i / nx and y = integer at t = j / ny; between two
  // events the segment is inside one cell, found from the interval's midpoint.
  int i = 1, j = 1;
  std::int64_t t_prev_num = 0;  // t in units of 1 / (nx * ny)
  const std::int64_t total = static_cast<std::int64_t>(nx) * ny;
  while (t_prev_num < total) {
    const std::int64_t tx = static_cast<std::int64_t>(i) * ny, ty = static_cast<std::int64_t>(j) * nx;
    const std::int64_t t = std::min(tx, ty);
    // The cell holding the midpoint of (t_prev, t): 2 * nx * ny * position = 2 * nx * ny * a + (t_prev + t) * d.
    const std::int64_t mid2 = t_prev_num + t;  // twice the midpoint's t, in units of 1 / total
    const auto floorDiv = [](std::int64_t num, std::int64_t den) { return num >= 0 ? num / den : -((-num + den - 1) / den); };
    const int cx = static_cast<int>(floorDiv(2 * total * a.x() + mid2 * dx, 2 * total));
    const int cy = static_cast<int>(floorDiv(2 * total * a.y() + mid2 * dy, 2 * total));
    if (blocked(cx, cy)) return false;
    visit(mask.indexOf(Eigen::Vector3i(cx, cy, 0)), static_cast<double>(t - t_prev_num) / static_cast<double>(total));
    if (tx == ty && t < total) {
      // Through a grid point: the cells beside the diagonal step must not both be blocked.
      const int gx = static_cast<int>(a.x() + (dx > 0 ? i : -i)), gy = static_cast<int>(a.y() + (dy > 0 ? j : -j));
      const int next_x = dx > 0 ? gx : gx - 1, next_y = dy > 0 ? gy : gy - 1;  // the cell after the point
      if (blocked(next_x, cy) && blocked(cx, next_y)) return false;
    }
    if (tx <= ty) ++i;
    if (ty <= tx) ++j;
    t_prev_num = t;
  }
  return true;
}

}  // namespace brigade::planning
