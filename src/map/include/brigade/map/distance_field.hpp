#pragma once
// Exact Euclidean distance from every cell centre to the nearest occupied cell centre, by the
// separable linear-time transform of Felzenszwalb and Huttenlocher (squared distances along x,
// then y, then z, each pass a lower envelope of parabolas).

#include <limits>
#include <vector>

#include "brigade/map/voxel_grid.hpp"

namespace brigade::map {

class DistanceField {
 public:
  DistanceField() = default;
  DistanceField(GridGeometry geometry, std::vector<float> distance_m)
      : geometry_(geometry), distance_(std::move(distance_m)) {}

  const GridGeometry& geometry() const { return geometry_; }
  /// Metres; +infinity when the grid has no occupied cell at all.
  float at(const Eigen::Vector3i& c) const { return distance_[geometry_.indexOf(c)]; }
  /// Distance of the cell holding `p`; +infinity outside the grid (callers decide what the
  /// outside means: planners treat it as blocked, the likelihood grid as far from everything).
  float atWorld(const Eigen::Vector3d& p) const {
    const auto c = geometry_.cellOf(p);
    return geometry_.contains(c) ? at(c) : std::numeric_limits<float>::infinity();
  }
  const std::vector<float>& values() const { return distance_; }

 private:
  GridGeometry geometry_;
  std::vector<float> distance_;
};

/// Distance to the nearest occupied cell; unknown and free cells are both "not an obstacle".
DistanceField computeDistanceField(const VoxelGrid& grid);

/// Squared distances in cells, in place: `f` holds 0 at sites and +infinity elsewhere, laid out
/// as a GridGeometry index (x fastest). Exposed for grids other than VoxelGrid.
void squaredDistanceTransform(std::vector<float>& f, const Eigen::Vector3i& size);

}  // namespace brigade::map
