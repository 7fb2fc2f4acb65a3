#pragma once
// OctoMap binary trees (.bt). The byte stream is checked by our own bounded scan before liboctomap
// builds the tree, because liboctomap's reader recurses without a depth limit and reads past the
// end of truncated files.

#include <filesystem>
#include <vector>

#include <Eigen/Core>

namespace brigade::io {

/// A leaf of the tree: a cube of side `size` (resolution x 2^k for pruned leaves).
struct OctomapLeaf {
  Eigen::Vector3d center;
  double size = 0;
};

/// The leaves of an OctoMap, in liboctomap's iteration order. Cells in neither list are unknown.
struct OctomapLeaves {
  double resolution = 0;
  std::vector<OctomapLeaf> occupied;
  std::vector<OctomapLeaf> free;
  /// Extent of all leaves (occupied and free), as liboctomap's getMetricMin/Max report it.
  Eigen::Vector3d metric_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d metric_max = Eigen::Vector3d::Zero();

  /// Occupied cells at `resolution` once pruned leaves are expanded.
  std::size_t occupiedCellCount() const;
  /// Extent of the occupied leaves only.
  void occupiedBounds(Eigen::Vector3d& min, Eigen::Vector3d& max) const;
};

OctomapLeaves readOctomap(const std::filesystem::path& path);
OctomapLeaves parseOctomap(std::string_view bytes, const std::filesystem::path& source);

/// Writes an OctoMap binary tree with the given cell centres marked occupied and free.
void writeOctomap(const std::filesystem::path& path, double resolution,
                  const std::vector<Eigen::Vector3d>& occupied_centers,
                  const std::vector<Eigen::Vector3d>& free_centers = {});

}  // namespace brigade::io
