#include "brigade/core/polyline.hpp"

#include <algorithm>
#include <limits>

namespace brigade {

PathPosition closestOnPath(const std::vector<Eigen::Vector3d>& path, const Eigen::Vector3d& p, std::size_t from_segment, bool planar) {
  PathPosition best;
  best.distance_m = std::numeric_limits<double>::infinity();
  if (path.empty()) return best;
  auto flat = [&](Eigen::Vector3d v) {
    if (planar) v.z() = 0;
    return v;
  };
  if (path.size() == 1) return {0, 0.0, path[0], (flat(path[0]) - flat(p)).norm()};
  double along = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector3d a = path[i], b = path[i + 1];
    const Eigen::Vector3d ab = flat(b - a);
    const double len2 = ab.squaredNorm();
    const double seg_len = (b - a).norm();
    if (i >= from_segment) {
      const double t = len2 > 0 ? std::clamp(flat(p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const Eigen::Vector3d q = a + t * (b - a);
      const double d = (flat(q) - flat(p)).norm();
      if (d < best.distance_m) best = {i, along + t * seg_len, q, d};
    }
    along += seg_len;
  }
  return best;
}

Eigen::Vector3d pointAlong(const std::vector<Eigen::Vector3d>& path, const PathPosition& from, double distance_m) {
  if (path.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d at = from.closest;
  double left = distance_m;
  for (std::size_t i = from.segment; i + 1 < path.size(); ++i) {
    const Eigen::Vector3d next = path[i + 1];
    const double d = (next - at).norm();
    if (d >= left) return at + (next - at) * (d > 0 ? left / d : 0.0);
    left -= d;
    at = next;
  }
  return path.back();
}

std::vector<VertexAhead> verticesAhead(const std::vector<Eigen::Vector3d>& path, const PathPosition& from, double horizon_m) {
  std::vector<VertexAhead> out;
  double along = 0;
  Eigen::Vector3d prev = from.closest;
  for (std::size_t i = from.segment + 1; i < path.size(); ++i) {
    along += (path[i] - prev).norm();
    prev = path[i];
    if (along >= horizon_m - 1e-9) break;
    out.push_back({along, i});
  }
  return out;
}

double pathLength(const std::vector<Eigen::Vector3d>& path) {
  double l = 0;
  for (std::size_t i = 1; i < path.size(); ++i) l += (path[i] - path[i - 1]).norm();
  return l;
}

}  // namespace brigade
