#pragma once
// A scan laid out ring by ring, each ring in firing order: the layout LOAM's curvature needs.
// Ring ids come from the point's ring field (A-LOAM's elevation formula breaks on Ouster's beam
// spacing); the firing order from the point's time, or its azimuth when the scan has no times.

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/angles.hpp"
#include "brigade/msgs/sensors.hpp"
#include "brigade/odometry/params.hpp"

namespace brigade::odometry {

struct OrganizedScan {
  std::vector<Eigen::Vector3f> points;      ///< sensor frame
  std::vector<float> time;                  ///< seconds after the sweep start (firing phase)
  std::vector<std::uint16_t> ring;
  std::vector<std::uint32_t> ring_begin;    ///< ring r is [ring_begin[r], ring_begin[r + 1])
  double column_step_s = 0;                 ///< firing period of one column (median step)
  double sweep_s = 0;                       ///< time of the last point

  std::size_t size() const { return points.size(); }
  std::size_t rings() const { return ring_begin.empty() ? 0 : ring_begin.size() - 1; }
};

/// Drops non-finite points and points outside [min_range, max_range]; orders by ring, then by
/// firing time. A cloud without a ring column is one ring. `assumed_sweep_s` is used for the
/// azimuth phase when the cloud has no time column.
OrganizedScan organizeScan(const msgs::PointCloud& cloud, const FeatureParams& params,
                           double assumed_sweep_s = 0.1);

/// The pose at fraction s in [0, 1] of `motion` (constant velocity: slerp and linear).
Pose3 interpolateMotion(const Pose3& motion, double s);

/// Moves every point to where the sensor saw it from its pose at the sweep start, given the
/// sensor's motion over `interval_s` seconds (in the start frame; constant velocity).
void deskewToStart(OrganizedScan& scan, const Pose3& motion, double interval_s);

/// Re-deskews points that were deskewed with the motion `applied` as if with `wanted` (both over
/// `interval_s`). Deskewing with the motion of the previous interval and estimating the pose from
/// the result is only marginally stable (the error alternates in sign and never decays); doing
/// it again with the motion the current estimate implies converges, so scan-to-map re-deskews
/// its query points on each iteration.
class MotionCorrection {
 public:
  MotionCorrection(const Pose3& applied, const Pose3& wanted, double interval_s, double span_s);
  Eigen::Vector3f operator()(const Eigen::Vector3f& p, float time) const {
    const int k = std::clamp(static_cast<int>(time * scale_ + 0.5f), 0, kKnots);
    return R_[k] * p + t_[k];
  }

 private:
  static constexpr int kKnots = 256;
  float scale_ = 0;
  std::array<Eigen::Matrix3f, kKnots + 1> R_;
  std::array<Eigen::Vector3f, kKnots + 1> t_;
};

}  // namespace brigade::odometry
