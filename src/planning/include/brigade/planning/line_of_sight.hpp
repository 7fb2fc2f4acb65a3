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

#include <cstdint>
#include <cstdlib>

#include <Eigen/Core>

namespace brigade::planning {

/// A blocked mask with its grid size (x fastest). Outside counts as blocked.
struct CellMask {
  const std::uint8_t* blocked = nullptr;
  Eigen::Vector3i size = Eigen::Vector3i::Zero();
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
template <class Visit>
bool walkSegment(const CellMask& mask, const Eigen::Vector3i& a, const Eigen::Vector3i& b, Visit&& visit) {
  if (mask.isBlocked(a)) return false;
  const Eigen::Vector3i d = b - a;
  const Eigen::Vector3i n = d.cwiseAbs();
  const Eigen::Vector3i step(d.x() > 0 ? 1 : -1, d.y() > 0 ? 1 : -1, d.z() > 0 ? 1 : -1);
  Eigen::Vector3i c = a, k = Eigen::Vector3i::Zero();
  // The k-th crossing on axis i happens at t = (2k + 1) / (2 n_i); fractions compared exactly.
  const std::int64_t total = 2LL * std::max(1, n.x()) * std::max(1, n.y()) * std::max(1, n.z());
  auto crossingTime = [&](int i) -> std::int64_t {  // in units of 1 / total
    return (2LL * k[i] + 1) * (total / (2LL * n[i]));
  };
  std::int64_t t_prev = 0;
  while (k.x() < n.x() || k.y() < n.y() || k.z() < n.z()) {
    std::int64_t t = total;
    for (int i = 0; i < 3; ++i)
      if (k[i] < n[i]) t = std::min(t, crossingTime(i));
    int axes[3], m = 0;
    for (int i = 0; i < 3; ++i)
      if (k[i] < n[i] && crossingTime(i) == t) axes[m++] = i;
    visit(mask.indexOf(c), static_cast<double>(t - t_prev) / static_cast<double>(total));
    t_prev = t;
    if (m == 2) {
      Eigen::Vector3i s0 = c, s1 = c;
      s0[axes[0]] += step[axes[0]];
      s1[axes[1]] += step[axes[1]];
      if (mask.isBlocked(s0) && mask.isBlocked(s1)) return false;  // squeezing between diagonal cells
    } else if (m == 3) {
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          Eigen::Vector3i s = c;
          s[i] += step[i];
          if (j != i) s[j] += step[j];
          if (mask.isBlocked(s)) return false;  // through a vertex: all six neighbours must be free
        }
    }
    for (int q = 0; q < m; ++q) {
      c[axes[q]] += step[axes[q]];
      ++k[axes[q]];
    }
    if (mask.isBlocked(c)) return false;
  }
  visit(mask.indexOf(c), static_cast<double>(total - t_prev) / static_cast<double>(total));
  return true;
}

inline bool lineOfSight(const CellMask& mask, const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  return walkSegment(mask, a, b, [](std::size_t, double) {});
}

}  // namespace brigade::planning
