#pragma once
// The cells a ray crosses, in order (Amanatides and Woo's traversal): free-space insertion into
// an occupancy grid and ray casting into the prior map walk the same way.

#include <limits>

#include <Eigen/Core>

#include "brigade/map/grid_geometry.hpp"

namespace brigade::map {

/// Calls `visit(cell, t)` for each cell the ray origin + t * dir (dir a unit vector) enters from
/// t = t_begin on, starting with `first` (the cell holding the ray's point at t_begin), with the
/// distance t at which the ray enters it, until `visit` returns false. Cells outside the grid are
/// visited too: the visitor decides what the outside means.
template <class Visit>
void traverseVoxels(const GridGeometry& g, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_begin,
                    Eigen::Vector3i first, Visit&& visit) {
  const Eigen::Vector3d start = origin + dir * t_begin;
  Eigen::Vector3i c = first, step;
  Eigen::Vector3d t_max, t_delta;
  for (int a = 0; a < 3; ++a) {
    if (dir[a] > 0) {
      step[a] = 1;
      t_max[a] = t_begin + ((g.origin[a] + (c[a] + 1) * g.resolution) - start[a]) / dir[a];
      t_delta[a] = g.resolution / dir[a];
    } else if (dir[a] < 0) {
      step[a] = -1;
      t_max[a] = t_begin + ((g.origin[a] + c[a] * g.resolution) - start[a]) / dir[a];
      t_delta[a] = -g.resolution / dir[a];
    } else {
      step[a] = 0;
      t_max[a] = std::numeric_limits<double>::infinity();
      t_delta[a] = std::numeric_limits<double>::infinity();
    }
  }
  double t = t_begin;
  while (visit(static_cast<const Eigen::Vector3i&>(c), t)) {
    int a = 0;
    if (t_max[1] < t_max[a]) a = 1;
    if (t_max[2] < t_max[a]) a = 2;
    t = t_max[a];
    t_max[a] += t_delta[a];
    c[a] += step[a];
  }
}

}  // namespace brigade::map
