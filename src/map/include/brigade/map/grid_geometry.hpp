#pragma once
// The placement of a dense grid in the world: cubic cells of side `resolution`, cell (0, 0, 0)
// with its minimum corner at `origin`, `size` cells per axis. Cell boundaries of grids built from
// OctoMaps sit on multiples of the resolution, as OctoMap's own keys do.

#include <cmath>
#include <cstddef>

#include <Eigen/Core>

namespace brigade::map {

struct GridGeometry {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double resolution = 1.0;
  Eigen::Vector3i size = Eigen::Vector3i::Zero();

  /// The smallest grid aligned to multiples of `resolution` that covers [min, max].
  static GridGeometry covering(const Eigen::Vector3d& min, const Eigen::Vector3d& max,
                               double resolution);

  std::size_t cellCount() const {
    return static_cast<std::size_t>(size.x()) * size.y() * size.z();
  }
  Eigen::Vector3d maxCorner() const { return origin + size.cast<double>() * resolution; }

  bool contains(const Eigen::Vector3i& c) const {
    return c.x() >= 0 && c.y() >= 0 && c.z() >= 0 && c.x() < size.x() && c.y() < size.y() &&
           c.z() < size.z();
  }
  /// The cell holding a world point (floor), which may lie outside the grid.
  Eigen::Vector3i cellOf(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = (p - origin) / resolution;
    return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())),
            static_cast<int>(std::floor(q.z()))};
  }
  bool contains(const Eigen::Vector3d& p) const { return contains(cellOf(p)); }
  Eigen::Vector3d centerOf(const Eigen::Vector3i& c) const {
    return origin + (c.cast<double>() + Eigen::Vector3d::Constant(0.5)) * resolution;
  }
  /// Row-major with x fastest: index = (z * size.y + y) * size.x + x.
  std::size_t indexOf(const Eigen::Vector3i& c) const {
    return (static_cast<std::size_t>(c.z()) * size.y() + c.y()) * size.x() + c.x();
  }
  Eigen::Vector3i cellAt(std::size_t index) const {
    const std::size_t sx = size.x(), sy = size.y();
    return {static_cast<int>(index % sx), static_cast<int>((index / sx) % sy),
            static_cast<int>(index / (sx * sy))};
  }
};

}  // namespace brigade::map
