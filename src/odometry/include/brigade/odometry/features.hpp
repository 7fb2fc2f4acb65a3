#pragma once
// LOAM's features (Zhang and Singh, RSS 2014; A-LOAM's scanRegistration): per ring, the
// curvature over +-5 neighbours; per sector, the sharpest points as edges and the smoothest as
// planes, with picked points' neighbours suppressed and points on occlusion borders or on
// surfaces grazed by the beam rejected (LOAM's two unreliable cases).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "brigade/odometry/organized_scan.hpp"
#include "brigade/odometry/params.hpp"

namespace brigade::odometry {

/// Points with their ring (scan-to-scan looks for the second line/plane point on other rings).
/// Times let scan-to-map re-deskew them (MotionCorrection).
struct FeatureCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<std::uint16_t> ring;
  std::vector<float> time;  ///< seconds after the sweep start
  std::size_t size() const { return points.size(); }
  void push(const Eigen::Vector3f& p, std::uint16_t r, float t) {
    points.push_back(p);
    ring.push_back(r);
    time.push_back(t);
  }
};

struct ScanFeatures {
  FeatureCloud sharp;       ///< edge queries (curvature > threshold, the sharpest per sector)
  FeatureCloud less_sharp;  ///< edge targets (includes sharp)
  FeatureCloud flat;        ///< plane queries
  FeatureCloud less_flat;   ///< plane targets (every non-edge point, voxelised)
};

/// Curvature of point i (LOAM's c, squared norm of the summed differences) or a negative value
/// where the window leaves the ring or spans a gap of missing columns.
std::vector<float> computeCurvature(const OrganizedScan& scan, const FeatureParams& params);

ScanFeatures extractFeatures(const OrganizedScan& scan, const FeatureParams& params);

/// One point per voxel: the centroid of the points that fall in it (ring of the first one, mean
/// time).
FeatureCloud voxelDownsample(const FeatureCloud& cloud, double voxel_m);
std::vector<Eigen::Vector3f> voxelDownsample(const std::vector<Eigen::Vector3f>& points, double voxel_m);

}  // namespace brigade::odometry
