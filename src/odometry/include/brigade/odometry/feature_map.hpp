#pragma once
// The local feature map of scan-to-map: one point per voxel (so revisiting a place adds nothing),
// dropped beyond a radius of the robot (bounded memory wherever it goes), indexed by two KD-trees:
// a main tree, rebuilt only when the points added since exceed a share of it, and a small tree
// of those recent points, rebuilt on every insert. A query merges both: the cost of a full
// rebuild per scan (A-LOAM's) is paid only when the map has grown.

#include <cstdint>
#include <unordered_set>
#include <vector>

#include <Eigen/Core>

#include "brigade/odometry/kd_tree.hpp"

namespace brigade::odometry {

class FeatureMap {
 public:
  FeatureMap(double voxel_m, double radius_m, double rebuild_fraction);

  /// Adds map-frame points whose voxel is still empty; drops voxels beyond the radius of
  /// `centre` when the main tree is rebuilt.
  void insert(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& centre);
  /// Up to k nearest map points, nearest first; returns how many.
  std::size_t nearest(const Eigen::Vector3f& query, std::size_t k, Eigen::Vector3f* points, float* sq_distances) const;

  std::size_t size() const { return main_.size() + recent_.size(); }
  bool empty() const { return size() == 0; }
  /// Every map point (main then recent).
  std::vector<Eigen::Vector3f> points() const;
  double voxel() const { return voxel_; }

 private:
  void rebuild(const Eigen::Vector3f& centre);
  double voxel_;
  float inverse_voxel_;
  double radius_;
  double rebuild_fraction_;
  std::unordered_set<std::uint64_t> occupied_;  ///< voxels holding a point
  PointKdTree main_;
  PointKdTree recent_;
  std::vector<Eigen::Vector3f> recent_points_;
};

}  // namespace brigade::odometry
