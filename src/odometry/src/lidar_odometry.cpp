#include "brigade/odometry/lidar_odometry.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "brigade/odometry/pose_solver.hpp"
#include "neighbourhood.hpp"

namespace brigade::odometry {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// Every k-th point so that at most `cap` remain (evenly spread, deterministic).
FeatureCloud subsample(FeatureCloud cloud, int cap) {
  if (static_cast<int>(cloud.size()) <= cap) return cloud;
  FeatureCloud out;
  const double step = static_cast<double>(cloud.size()) / cap;
  for (int i = 0; i < cap; ++i) {
    const auto k = static_cast<std::size_t>(i * step);
    out.push(cloud.points[k], cloud.ring[k], cloud.time[k]);
  }
  return out;
}

void correct(FeatureCloud& cloud, const MotionCorrection& fix) {
  for (std::size_t i = 0; i < cloud.size(); ++i) cloud.points[i] = fix(cloud.points[i], cloud.time[i]);
}

std::vector<Eigen::Vector3f> transformed(const std::vector<Eigen::Vector3f>& pts, const Pose3& T) {
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  std::vector<Eigen::Vector3f> out(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) out[i] = R * pts[i] + t;
  return out;
}

double smallestEigenvalue(const Eigen::Matrix3d& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(m, Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0);
}

/// Removes the components of `v` along the eigenvectors of `information` whose eigenvalue is
/// below `threshold` (the solution remapping of Zhang et al.). Returns whether any was removed;
/// `removed_directions` (if given) becomes the projector onto them.
bool keepConstrained(Eigen::Vector3d& v, const Eigen::Matrix3d& information, double threshold,
                     Eigen::Matrix3d* removed_directions = nullptr) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(information);
  bool removed = false;
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  if (removed_directions) removed_directions->setZero();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = es.eigenvectors().col(i);
    if (es.eigenvalues()(i) < threshold) {
      removed = true;
      if (removed_directions) *removed_directions += e * e.transpose();
    } else {
      out += e * e.dot(v);
    }
  }
  v = out;
  return removed;
}

}  // namespace

LidarOdometry::LidarOdometry(OdometryParams params, const Pose3& base_from_lidar, const Pose3& start_pose)
    : params_(params),
      base_from_lidar_(base_from_lidar),
      map_from_lidar_(start_pose * base_from_lidar),
      edge_map_(params.mapping.corner_voxel_m, params.mapping.map_radius_m, params.mapping.rebuild_fraction),
      plane_map_(params.mapping.surf_voxel_m, params.mapping.map_radius_m, params.mapping.rebuild_fraction) {}

Eigen::Matrix3d LidarOdometry::toLidar(const Eigen::Matrix3d& body_rotation) const {
  const Eigen::Matrix3d& R = base_from_lidar_.linear();
  return R.transpose() * body_rotation * R;
}

Pose3 LidarOdometry::sweepMotion(const Pose3& motion, const std::optional<Pose3>& sweep_rotation) {
  Pose3 out = motion;
  if (sweep_rotation) out.linear() = sweep_rotation->linear();
  return out;
}

OdometryEstimate LidarOdometry::process(const msgs::PointCloud& cloud, double stamp_s, const ImuInput& imu) {
  const auto t_start = Clock::now();
  OdometryEstimate est;
  const double dt = scans_ == 0 ? 0.0 : stamp_s - last_stamp_;
  // Constant velocity: the last measured motion, scaled to this interval; the gyro's rotation
  // when there is one.
  Pose3 predicted = (scans_ > 0 && motion_dt_ > 0) ? interpolateMotion(motion_, dt / motion_dt_) : Pose3::Identity();
  if (scans_ > 0 && imu.since_last_scan) predicted.linear() = toLidar(*imu.since_last_scan);
  // The gyro's rotation over this sweep, as a motion over dt (the deskew's constant rate).
  std::optional<Pose3> sweep_rotation;
  if (imu.over_sweep && imu.sweep_s > 0 && dt > 0) {
    Pose3 r = Pose3::Identity();
    r.linear() = toLidar(*imu.over_sweep);
    sweep_rotation = interpolateMotion(r, dt / imu.sweep_s);
  }
  const std::optional<Eigen::Quaterniond> imu_orientation = imu.orientation;

  OrganizedScan scan = organizeScan(cloud, params_.features);
  est.points = static_cast<int>(scan.size());
  const bool deskew = params_.deskew && scans_ > 0 && dt > 0;
  const Pose3 applied = sweepMotion(predicted, sweep_rotation);
  if (deskew) deskewToStart(scan, applied, dt);
  ScanFeatures features = extractFeatures(scan, params_.features);
  est.extract_ms = msSince(t_start);

  const Pose3 previous = map_from_lidar_;
  Pose3 map_from_lidar = map_from_lidar_ * predicted;
  const bool usable = static_cast<int>(features.flat.size() + features.less_flat.size()) >= params_.degeneracy.min_features;
  if (scans_ == 0) {
    map_from_lidar = map_from_lidar_;  // the surveyed start: measured, unless the scan says nothing
    est.reliable = usable;
  } else if (!usable) {
    est.reliable = false;
  } else {
    const auto t1 = Clock::now();
    int matches = 0;
    Pose3 last_from_current = predicted;
    if (last_features_.sharp.size() + last_features_.less_flat.size() > 0)
      last_from_current = scanToScan(features, predicted, matches);
    est.scan_to_scan_ms = msSince(t1);
    const auto t2 = Clock::now();
    map_from_lidar = scanToMap(features, map_from_lidar_ * last_from_current, deskew ? dt : 0.0, applied, sweep_rotation,
                               imu_orientation, est);
    est.mapping_ms = msSince(t2);
  }
  if (deskew && (usable || scans_ == 0)) {
    // Deskew again with the motion the final estimate implies.
    const MotionCorrection fix(applied, sweepMotion(previous.inverse() * map_from_lidar, sweep_rotation), dt, scan.sweep_s);
    for (std::size_t i = 0; i < scan.size(); ++i) scan.points[i] = fix(scan.points[i], scan.time[i]);
    correct(features.sharp, fix);
    correct(features.less_sharp, fix);
    correct(features.flat, fix);
    correct(features.less_flat, fix);
  }

  if (scans_ == 0 || usable) {
    const Eigen::Vector3f centre = map_from_lidar.translation().cast<float>();
    edge_map_.insert(transformed(voxelDownsample(features.less_sharp.points, params_.mapping.corner_voxel_m), map_from_lidar),
                     centre);
    plane_map_.insert(transformed(voxelDownsample(features.less_flat.points, params_.mapping.surf_voxel_m), map_from_lidar),
                      centre);
    last_features_ = std::move(features);
    last_edges_.build(last_features_.less_sharp);
    last_planes_.build(last_features_.less_flat);
  } else {
    last_features_ = {};  // the next scan goes straight to the map from the prediction
    last_edges_.build({});
    last_planes_.build({});
  }
  registered_ = transformed(scan.points, map_from_lidar);

  // A scan that measured its motion updates the velocity; an unreliable one keeps the last
  // measured velocity, so an unconstrained direction cannot feed its own drift back through the
  // prediction.
  if (scans_ > 0 && dt > 0 && est.reliable) {
    motion_ = previous.inverse() * map_from_lidar;
    motion_dt_ = dt;
  } else if (scans_ > 0 && usable && !unconstrained_translation_.isZero()) {
    // Nor is a velocity held along a direction this scan could not measure: the prediction
    // along it stops (map frame, then back to the lidar frame the motion is applied in).
    const Eigen::Matrix3d R = map_from_lidar.linear();
    motion_.translation() = R.transpose() * (Eigen::Matrix3d::Identity() - unconstrained_translation_) * R * motion_.translation();
  }
  map_from_lidar_ = map_from_lidar;
  last_stamp_ = stamp_s;
  ++scans_;

  est.pose = map_from_lidar * base_from_lidar_.inverse();
  if (motion_dt_ > 0) {
    // The motion in the base frame: base_k^-1 base_k+1 = B motion B^-1.
    const Pose3 base_motion = base_from_lidar_ * motion_ * base_from_lidar_.inverse();
    est.linear_velocity = base_motion.translation() / motion_dt_;
    const Eigen::AngleAxisd aa(base_motion.linear());
    est.angular_velocity = aa.axis() * aa.angle() / motion_dt_;
  }
  est.total_ms = msSince(t_start);
  return est;
}

void LidarOdometry::RingTrees::build(const FeatureCloud& cloud) {
  std::size_t rings = 0;
  for (auto r : cloud.ring) rings = std::max<std::size_t>(rings, r + 1u);
  trees.clear();
  trees.resize(rings);
  index.assign(rings, {});
  std::vector<std::vector<Eigen::Vector3f>> pts(rings);
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    pts[cloud.ring[i]].push_back(cloud.points[i]);
    index[cloud.ring[i]].push_back(i);
  }
  for (std::size_t r = 0; r < rings; ++r) trees[r].build(std::move(pts[r]));
  all.build(cloud.points);
}

int LidarOdometry::RingTrees::nearestInRing(std::size_t r, const Eigen::Vector3f& x, float max_sq, std::uint32_t skip,
                                            float& d2) const {
  if (r >= trees.size()) return -1;
  std::uint32_t k[2];
  float d[2];
  const std::size_t n = trees[r].nearest(x, 2, k, d);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t idx = index[r][k[i]];
    if (idx == skip || d[i] > max_sq) continue;
    d2 = d[i];
    return static_cast<int>(idx);
  }
  return -1;
}

Pose3 LidarOdometry::scanToScan(const ScanFeatures& current, const Pose3& guess, int& matches) {
  const auto& p = params_.scan_to_scan;
  const FeatureCloud& edges = last_features_.less_sharp;
  const FeatureCloud& planes = last_features_.less_flat;
  const float max_sq = static_cast<float>(p.max_match_sq_m2);
  const int near = static_cast<int>(std::floor(p.nearby_rings));
  Pose3 T = guess;
  std::vector<LineMatch> lines;
  std::vector<PlaneMatch> plane_matches;
  // The nearest point over rings [lo, hi] of `trees`, or -1.
  auto nearestOver = [&](const RingTrees& trees, int lo, int hi, const Eigen::Vector3f& x, std::uint32_t skip) {
    int best = -1;
    float best_d2 = max_sq;
    for (int r = std::max(0, lo); r <= hi; ++r) {
      float d2;
      const int i = trees.nearestInRing(static_cast<std::size_t>(r), x, best_d2, skip, d2);
      if (i >= 0 && d2 <= best_d2) best = i, best_d2 = d2;
    }
    return best;
  };
  for (int iter = 0; iter < p.iterations; ++iter) {
    lines.clear();
    plane_matches.clear();
    const Eigen::Vector3d c = T.translation();
    const Eigen::Matrix3f R = T.linear().cast<float>();
    const Eigen::Vector3f t = T.translation().cast<float>();
    std::uint32_t j;
    float d2;
    for (const auto& q : current.sharp.points) {
      const Eigen::Vector3f x = R * q + t;
      if (last_edges_.all.nearest(x, 1, &j, &d2) == 0 || d2 > max_sq) continue;
      // The nearest point of another nearby ring completes the line (LOAM).
      const int rj = edges.ring[j];
      const int below = nearestOver(last_edges_, rj - near, rj - 1, x, j);
      const int above = nearestOver(last_edges_, rj + 1, rj + near, x, j);
      int l = below;
      if (above >= 0 && (l < 0 || (edges.points[above] - x).squaredNorm() < (edges.points[l] - x).squaredNorm())) l = above;
      if (l < 0) continue;
      lines.push_back({x.cast<double>() - c, edges.points[j].cast<double>() - c, edges.points[l].cast<double>() - c});
    }
    for (const auto& q : current.flat.points) {
      const Eigen::Vector3f x = R * q + t;
      if (last_planes_.all.nearest(x, 1, &j, &d2) == 0 || d2 > max_sq) continue;
      // A second point on the same or a lower ring, a third on a higher one (LOAM).
      const int rj = planes.ring[j];
      const int l = nearestOver(last_planes_, rj - near, rj, x, j);
      const int m = nearestOver(last_planes_, rj + 1, rj + near, x, j);
      if (l < 0 || m < 0) continue;
      const Eigen::Vector3d pj = planes.points[j].cast<double>(), pl = planes.points[l].cast<double>(),
                            pm = planes.points[m].cast<double>();
      Eigen::Vector3d n = (pl - pj).cross(pm - pj);
      if (n.norm() < 1e-9) continue;
      n.normalize();
      plane_matches.push_back({x.cast<double>() - c, n, -n.dot(pj - c)});
    }
    matches = static_cast<int>(lines.size() + plane_matches.size());
    if (matches < params_.degeneracy.min_features) break;
    const PoseIncrement inc = solvePoseIncrement(lines, plane_matches, std::nullopt, p.huber_m, p.solver_iterations);
    T = applyIncrement(inc, c, T);
  }
  return T;
}

Pose3 LidarOdometry::scanToMap(const ScanFeatures& current, const Pose3& guess, double dt, const Pose3& applied_motion,
                               const std::optional<Pose3>& sweep_rotation, const std::optional<Eigen::Quaterniond>& imu,
                               OdometryEstimate& est) {
  const auto& p = params_.mapping;
  unconstrained_translation_.setZero();
  const FeatureCloud corner_queries = subsample(voxelDownsample(current.less_sharp, p.corner_voxel_m), p.max_corner_queries);
  const FeatureCloud surf_queries = subsample(voxelDownsample(current.less_flat, p.surf_voxel_m), p.max_surf_queries);
  FeatureCloud corners = corner_queries, surfs = surf_queries;
  const double span = dt > 0 ? std::max(0.1, dt) : 0.0;
  const std::size_t k = static_cast<std::size_t>(p.neighbours);
  const float max_sq = static_cast<float>(p.max_neighbour_sq_m2);
  Pose3 T = guess;
  std::vector<LineMatch> lines;
  std::vector<PlaneMatch> planes;
  std::vector<std::optional<LineMatch>> line_slots;
  std::vector<std::optional<PlaneMatch>> plane_slots;
  bool degenerate = false;
  for (int iter = 0; iter < p.iterations; ++iter) {
    lines.clear();
    planes.clear();
    if (dt > 0 && iter > 0) {
      const MotionCorrection fix(applied_motion, sweepMotion(map_from_lidar_.inverse() * T, sweep_rotation), dt, span);
      for (std::size_t i = 0; i < corners.size(); ++i) corners.points[i] = fix(corner_queries.points[i], corner_queries.time[i]);
      for (std::size_t i = 0; i < surfs.size(); ++i) surfs.points[i] = fix(surf_queries.points[i], surf_queries.time[i]);
    }
    const Eigen::Vector3d c = T.translation();
    const Eigen::Matrix3f R = T.linear().cast<float>();
    const Eigen::Vector3f t = T.translation().cast<float>();
    // The correspondence search (most of LOAM's time) runs in parallel: each query writes its
    // own slot and the matches are collected in query order, so the result does not depend on
    // the thread count.
    line_slots.assign(corners.size(), std::nullopt);
    plane_slots.assign(surfs.size(), std::nullopt);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, corners.size(), 64), [&](const tbb::blocked_range<std::size_t>& range) {
      Eigen::Vector3f nb[32];
      float d2[32];
      for (std::size_t qi = range.begin(); qi != range.end(); ++qi) {
        const Eigen::Vector3f x = R * corners.points[qi] + t;
        if (edge_map_.nearest(x, k, nb, d2) < k || d2[k - 1] > max_sq) continue;
        const Neighbourhood nh = principalAxes(nb, k);
        if (nh.eigenvalues(2) <= p.line_eigen_ratio * nh.eigenvalues(1)) continue;
        const Eigen::Vector3d u = nh.axes.col(2);
        line_slots[qi] = LineMatch{x.cast<double>() - c, nh.mean + 0.1 * u - c, nh.mean - 0.1 * u - c};
      }
    });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, surfs.size(), 64), [&](const tbb::blocked_range<std::size_t>& range) {
      Eigen::Vector3f nb[32];
      float d2[32];
      for (std::size_t qi = range.begin(); qi != range.end(); ++qi) {
        const Eigen::Vector3f x = R * surfs.points[qi] + t;
        if (plane_map_.nearest(x, k, nb, d2) < k || d2[k - 1] > max_sq) continue;
        // The plane through the neighbours' centroid along their least-spread direction. (A-LOAM
        // solves n . x = -1, which breaks down for planes through the map origin: here the
        // ground under the robot's start.)
        const Neighbourhood nh = principalAxes(nb, k);
        // A plane, not a line: neighbours along one ring's arc fit any plane through the arc,
        // and the tilted normals they give pull a climbing UAV's pitch (0.03 rad per metre).
        if (!(nh.eigenvalues(1) > p.plane_min_spread * nh.eigenvalues(2))) continue;
        const Eigen::Vector3d n = nh.axes.col(0);
        const double d = -n.dot(nh.mean);
        bool flat = true;
        for (std::size_t i = 0; i < k && flat; ++i) flat = std::abs(n.dot(nb[i].cast<double>()) + d) <= p.plane_residual_m;
        if (!flat) continue;
        plane_slots[qi] = PlaneMatch{x.cast<double>() - c, n, d + n.dot(c)};
      }
    });
    for (const auto& m : line_slots)
      if (m) lines.push_back(*m);
    for (const auto& m : plane_slots)
      if (m) planes.push_back(*m);
    est.edge_matches = static_cast<int>(lines.size());
    est.plane_matches = static_cast<int>(planes.size());
    if (est.edge_matches + est.plane_matches < params_.degeneracy.min_features) {
      degenerate = true;
      break;
    }
    std::optional<GravityPrior> gravity;
    if (imu && params_.imu_prior_weight > 0) {
      const RollPitchYaw rpy = rollPitchYawOf(imu->toRotationMatrix());
      const double yaw = yawOf(T * base_from_lidar_.inverse());
      const Eigen::Vector3d up_measured = rotationFromRollPitchYaw(rpy.roll, rpy.pitch, yaw) * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d up_guess = T.linear() * (base_from_lidar_.linear().transpose() * Eigen::Vector3d::UnitZ());
      gravity = GravityPrior{up_guess, up_measured, params_.imu_prior_weight};
    }
    PoseIncrement inc = solvePoseIncrement(lines, planes, gravity, p.huber_m, p.solver_iterations);
    est.translation_support = smallestEigenvalue(inc.translation_information);
    est.rotation_support = smallestEigenvalue(inc.rotation_information);
    // Along directions the matches do not constrain, keep the prediction.
    degenerate |= keepConstrained(inc.translation, inc.translation_information, params_.degeneracy.min_translation_support,
                                  &unconstrained_translation_);
    degenerate |= keepConstrained(inc.rotation, inc.rotation_information, params_.degeneracy.min_rotation_support);
    T = applyIncrement(inc, c, T);
  }
  if (degenerate) est.reliable = false;
  return T;
}

}  // namespace brigade::odometry
