#pragma once
// Where a robot is along a polyline path, and the point a given distance further on: what both
// path trackers (and the local planner's look-ahead) need.

#include <vector>

#include <Eigen/Core>

namespace brigade {

struct PathPosition {
  std::size_t segment = 0;  ///< index of the segment's first vertex
  double along_m = 0.0;     ///< distance from the path start to the closest point
  Eigen::Vector3d closest = Eigen::Vector3d::Zero();
  double distance_m = 0.0;  ///< from the query point to the closest point
};

/// The closest point of the path to `p`, searching segments from `from_segment` on (trackers keep
/// their progress so that a path crossing itself is followed in order). `planar` ignores z.
PathPosition closestOnPath(const std::vector<Eigen::Vector3d>& path, const Eigen::Vector3d& p, std::size_t from_segment = 0,
                           bool planar = false);
/// The point `distance_m` along the path after `from` (the last vertex if the path ends sooner).
Eigen::Vector3d pointAlong(const std::vector<Eigen::Vector3d>& path, const PathPosition& from, double distance_m);
double pathLength(const std::vector<Eigen::Vector3d>& path);

struct VertexAhead {
  double along_m = 0.0;    ///< distance along the path from the query position
  std::size_t index = 0;   ///< the vertex in the path
};
/// The path's vertices after `from`, with their distance along the path from it, those closer
/// than `horizon_m`.
std::vector<VertexAhead> verticesAhead(const std::vector<Eigen::Vector3d>& path, const PathPosition& from, double horizon_m);

}  // namespace brigade
