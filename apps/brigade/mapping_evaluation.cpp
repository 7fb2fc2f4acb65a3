#include "mapping_evaluation.hpp"

#include <algorithm>
#include <cmath>

#include "brigade/odometry/kd_tree.hpp"

namespace brigade::app {

io::Trajectory toTrajectory(const TimedPoses& poses) {
  io::Trajectory t;
  t.stamps = poses.t;
  for (const auto& q : poses.poses) t.poses.push_back(q);
  return t;
}


Pose3 TimedPoses::at(double time) const {
  if (t.empty()) return Pose3::Identity();
  if (time <= t.front()) return poses.front();
  if (time >= t.back()) return poses.back();
  const auto it = std::upper_bound(t.begin(), t.end(), time);
  const std::size_t j = static_cast<std::size_t>(it - t.begin()), i = j - 1;
  const double s = (time - t[i]) / (t[j] - t[i]);
  Pose3 out = Pose3::Identity();
  out.linear() = Eigen::Quaterniond(poses[i].linear()).slerp(s, Eigen::Quaterniond(poses[j].linear())).toRotationMatrix();
  out.translation() = (1 - s) * poses[i].translation() + s * poses[j].translation();
  return out;
}

double driftPercent(const std::vector<Pose3>& truth, const std::vector<Pose3>& estimate, const std::vector<double>& lengths,
                    std::size_t step) {
  const std::size_t n = std::min(truth.size(), estimate.size());
  if (n < 2) return 0;
  std::vector<double> dist(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) dist[i] = dist[i - 1] + (truth[i].translation() - truth[i - 1].translation()).norm();
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; i += step) {
    for (double len : lengths) {
      const auto it = std::lower_bound(dist.begin() + static_cast<std::ptrdiff_t>(i), dist.end(), dist[i] + len);
      if (it == dist.end()) continue;
      const std::size_t j = static_cast<std::size_t>(it - dist.begin());
      const Pose3 dt = truth[i].inverse() * truth[j], de = estimate[i].inverse() * estimate[j];
      sum += (dt.inverse() * de).translation().norm() / len;
      ++count;
    }
  }
  return count ? 100.0 * sum / static_cast<double>(count) : 0.0;
}

namespace {
double boxSurfaceDistance(const sim::SolidBox& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d outside = (b.min - p).cwiseMax(p - b.max).cwiseMax(0.0);
  if (outside.squaredNorm() > 0) return outside.norm();
  return (p - b.min).cwiseMin(b.max - p).minCoeff();  // inside: to the nearest face
}
}  // namespace

double distanceToSurfaces(const sim::World& world, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& b : world.solids) best = std::min(best, boxSurfaceDistance(b, p));
  return best;
}

std::vector<Eigen::Vector3d> groundFloorInnerWallSamples(const sim::World& world, double spacing) {
  std::vector<Eigen::Vector3d> out;
  auto indoor_ground_floor = [&](const Eigen::Vector3d& q) {
    if (world.insideSolid(q)) return false;
    bool roofed = false;
    for (const auto& b : world.solids) {
      const bool over = q.x() > b.min.x() && q.x() < b.max.x() && q.y() > b.min.y() && q.y() < b.max.y();
      if (!over) continue;
      if (b.min.z() > q.z() && b.min.z() < q.z() + 20.0) roofed = true;
      if (b.max.z() < q.z() && b.max.z() > world.ground_z + 1e-6) return false;  // a slab below: an upper floor
    }
    return roofed;
  };
  for (const auto& b : world.solids) {
    if (b.max.z() <= world.ground_z + 1e-6) continue;  // the ground itself
    for (int axis = 0; axis < 2; ++axis)
      for (int side = 0; side < 2; ++side) {
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        n[axis] = side ? 1.0 : -1.0;
        const double face = side ? b.max[axis] : b.min[axis];
        const int other = 1 - axis;
        for (double u = b.min[other] + spacing / 2; u < b.max[other]; u += spacing)
          for (double z = std::max(b.min.z(), world.ground_z) + spacing / 2; z < b.max.z(); z += spacing) {
            Eigen::Vector3d s;
            s[axis] = face;
            s[other] = u;
            s.z() = z;
            if (indoor_ground_floor(s + 0.15 * n)) out.push_back(s);
          }
      }
  }
  return out;
}

double coveredShare(const std::vector<Eigen::Vector3d>& samples, const std::vector<Eigen::Vector3f>& map_points, double radius) {
  if (samples.empty()) return 0;
  odometry::PointKdTree tree;
  tree.build(map_points);
  std::size_t hit = 0;
  for (const auto& s : samples) {
    std::uint32_t i;
    float d2;
    if (tree.nearest(s.cast<float>(), 1, &i, &d2) == 1 && d2 <= radius * radius) ++hit;
  }
  return static_cast<double>(hit) / static_cast<double>(samples.size());
}


}  // namespace brigade::app
