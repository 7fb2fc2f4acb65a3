#include "brigade/odometry/registration.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "brigade/odometry/features.hpp"
#include "brigade/odometry/kd_tree.hpp"
#include "brigade/odometry/pose_solver.hpp"
#include "neighbourhood.hpp"

namespace brigade::odometry {

void RegistrationParams::visit(ParamVisitor& v) {
  v.values("voxel_m", voxel_m, "voxel size of each stage, coarse to fine [m]", positive<double>());
  v.values("max_correspondence_m", max_correspondence_m, "match distance of each stage [m]", positive<double>());
  v.value("iterations_per_stage", iterations_per_stage, "ICP iterations per stage", {.min = 1, .max = 200});
  v.value("normal_neighbours", normal_neighbours, "target neighbours for a normal", {.min = 3, .max = 32});
  v.value("planarity_min", planarity_min, "least planarity of a target neighbourhood", {.min = 0.0, .max = 1.0});
  v.value("huber_m", huber_m, "Huber loss scale [m]", positive<double>());
  v.value("converged_translation_m", converged_translation_m, "stage ends below this step [m]", positive<double>());
  v.value("converged_rotation_rad", converged_rotation_rad, "stage ends below this step [rad]", positive<double>());
  v.value("min_fitness", min_fitness, "share of matched source points for a registration to count", {.min = 0.0, .max = 1.0});
  v.check(voxel_m.size() == max_correspondence_m.size() && !voxel_m.empty(), "max_correspondence_m",
          "needs one entry per voxel_m entry");
}

namespace {

std::vector<Eigen::Vector3f> validPoints(const std::vector<Eigen::Vector3f>& in) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(in.size());
  for (const auto& p : in)
    if (p.allFinite() && p.squaredNorm() > 1e-12f) out.push_back(p);
  return out;
}

struct NormalCloud {
  PointKdTree tree;
  std::vector<Eigen::Vector3d> normals;
  std::vector<char> usable;
};

NormalCloud withNormals(std::vector<Eigen::Vector3f> points, int k, double planarity_min) {
  NormalCloud nc;
  nc.tree.build(std::move(points));
  const auto& pts = nc.tree.points();
  nc.normals.resize(pts.size(), Eigen::Vector3d::UnitZ());
  nc.usable.assign(pts.size(), 0);
  std::vector<std::uint32_t> idx(static_cast<std::size_t>(k));
  std::vector<float> d2(static_cast<std::size_t>(k));
  std::vector<Eigen::Vector3f> near(static_cast<std::size_t>(k));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::size_t n = nc.tree.nearest(pts[i], static_cast<std::size_t>(k), idx.data(), d2.data());
    if (n < 3) continue;
    for (std::size_t j = 0; j < n; ++j) near[j] = pts[idx[j]];
    const Neighbourhood nh = principalAxes(near.data(), n);
    const double l0 = nh.eigenvalues(0), l1 = nh.eigenvalues(1);
    if (!(l1 > 0) || 1.0 - l0 / l1 < planarity_min) continue;
    nc.normals[i] = nh.axes.col(0);
    nc.usable[i] = 1;
  }
  return nc;
}

}  // namespace

RegistrationResult registerClouds(const std::vector<Eigen::Vector3f>& source_in, const std::vector<Eigen::Vector3f>& target_in,
                                  const Pose3& initial, const RegistrationParams& params) {
  RegistrationResult result;
  const auto source = validPoints(source_in);
  const auto target = validPoints(target_in);
  result.source_points = source.size();
  result.target_points = target.size();
  result.target_from_source = initial;
  if (source.empty() || target.empty()) return result;

  Pose3 T = initial;
  for (std::size_t stage = 0; stage < params.voxel_m.size(); ++stage) {
    const double voxel = params.voxel_m[stage];
    const double max_d = params.max_correspondence_m[stage];
    const auto src = voxelDownsample(source, voxel);
    const NormalCloud tgt = withNormals(voxelDownsample(target, voxel), params.normal_neighbours, params.planarity_min);
    std::vector<PlaneMatch> matches;
    for (int it = 0; it < params.iterations_per_stage; ++it) {
      matches.clear();
      const Eigen::Vector3d c = T.translation();
      const Eigen::Matrix3f R = T.linear().cast<float>();
      const Eigen::Vector3f t = T.translation().cast<float>();
      double sq = 0;
      for (const auto& p : src) {
        const Eigen::Vector3f x = R * p + t;
        std::uint32_t j;
        float d2;
        if (tgt.tree.nearest(x, 1, &j, &d2) == 0 || d2 > max_d * max_d || !tgt.usable[j]) continue;
        const Eigen::Vector3d n = tgt.normals[j];
        const Eigen::Vector3d q = tgt.tree.point(j).cast<double>();
        matches.push_back({x.cast<double>() - c, n, -n.dot(q - c)});
        const double r = n.dot(x.cast<double>() - q);
        sq += r * r;
      }
      ++result.iterations;
      if (matches.size() < 6) break;
      result.fitness = static_cast<double>(matches.size()) / static_cast<double>(src.size());
      result.rmse_m = std::sqrt(sq / static_cast<double>(matches.size()));
      const PoseIncrement inc = solvePoseIncrement({}, matches, std::nullopt, params.huber_m, 10);
      T = applyIncrement(inc, c, T);
      if (inc.translation.norm() < params.converged_translation_m && inc.rotation.norm() < params.converged_rotation_rad) break;
    }
  }
  result.target_from_source = T;
  result.converged = result.fitness >= params.min_fitness;
  return result;
}

}  // namespace brigade::odometry
