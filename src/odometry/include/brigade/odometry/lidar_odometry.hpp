#pragma once
// LIDAR odometry and mapping (LOAM, DESIGN.md section 3; A-LOAM's structure): per scan, deskew
// with the constant-velocity motion, extract features, scan-to-scan odometry against the previous
// scan's features, then scan-to-map refinement against the local feature maps, and insert the
// scan's features into them. Poses are of the sensor's base_link in the map frame at the sweep
// start; the estimate starts at the robot's surveyed start pose, so map is the arena frame.

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "brigade/core/angles.hpp"
#include "brigade/msgs/sensors.hpp"
#include "brigade/odometry/feature_map.hpp"
#include "brigade/odometry/features.hpp"
#include "brigade/odometry/params.hpp"

namespace brigade::odometry {

struct OdometryEstimate {
  Pose3 pose = Pose3::Identity();            ///< base_link in map, at the sweep start
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   ///< base frame [m/s]
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< base frame [rad/s]
  /// False when a direction was unconstrained or the scan had too few features: the pose is
  /// then the motion prediction along the unconstrained directions.
  bool reliable = true;
  double translation_support = 0;  ///< smallest eigenvalue of the translation information
  double rotation_support = 0;     ///< smallest eigenvalue of the rotation information [m^2]
  int points = 0;                  ///< valid points in the scan
  int edge_matches = 0, plane_matches = 0;
  double extract_ms = 0, scan_to_scan_ms = 0, mapping_ms = 0, total_ms = 0;
};

/// What the IMU tells about a sweep, all of the body (base_link), any of it optional. The gyro's
/// rotations predict the attitude (a UAV tilts by tenths of a radian within a sweep when it
/// accelerates, more than scan matching recovers from a constant-velocity guess) and deskew the
/// sweep; the orientation's roll and pitch anchor the attitude to gravity.
struct ImuInput {
  std::optional<Eigen::Quaterniond> orientation;   ///< body in the world at the sweep start (its yaw is ignored)
  std::optional<Eigen::Matrix3d> since_last_scan;  ///< body rotation from the last sweep start to this one
  std::optional<Eigen::Matrix3d> over_sweep;       ///< body rotation from this sweep's start to its end
  double sweep_s = 0.1;                            ///< the span `over_sweep` covers
};

class LidarOdometry {
 public:
  /// `base_from_lidar` is the LIDAR's mounting on the body (from the onboard configuration).
  LidarOdometry(OdometryParams params, const Pose3& base_from_lidar, const Pose3& start_pose);

  /// One sweep; `stamp_s` is the sweep start time in seconds (any origin).
  OdometryEstimate process(const msgs::PointCloud& scan, double stamp_s, const ImuInput& imu = {});

  /// The last scan, deskewed, in the map frame (LOAM's registered cloud).
  const std::vector<Eigen::Vector3f>& registeredScan() const { return registered_; }
  const FeatureMap& edgeMap() const { return edge_map_; }
  const FeatureMap& planeMap() const { return plane_map_; }
  const OdometryParams& params() const { return params_; }
  std::size_t scans() const { return scans_; }

 private:
  Pose3 scanToScan(const ScanFeatures& current, const Pose3& guess_last_current, int& matches);
  /// `dt` > 0: the features were deskewed with `applied_motion` over dt; each iteration
  /// re-deskews them with the motion its estimate implies.
  Pose3 scanToMap(const ScanFeatures& current, const Pose3& guess_map_lidar, double dt, const Pose3& applied_motion,
                  const std::optional<Pose3>& sweep_rotation, const std::optional<Eigen::Quaterniond>& imu,
                  OdometryEstimate& est);
  /// The motion over `dt` the deskew assumes: the gyro's rotation over the sweep (scaled to dt)
  /// when there is one, else the given motion's; the given motion's translation.
  static Pose3 sweepMotion(const Pose3& motion, const std::optional<Pose3>& sweep_rotation);
  Eigen::Matrix3d toLidar(const Eigen::Matrix3d& body_rotation) const;

  OdometryParams params_;
  Pose3 base_from_lidar_;
  Pose3 map_from_lidar_;                 ///< at the last sweep start
  Pose3 motion_ = Pose3::Identity();     ///< last sweep start -> this one (lidar frame)
  double motion_dt_ = 0;                 ///< seconds that motion took
  /// Projector onto the translation directions the last scan-to-map left unconstrained (map
  /// frame; zero when it constrained all three). The held velocity has no component along them:
  /// beside a wall with nothing below, a climb's vertical velocity held through the degenerate
  /// scans ran the height away by 7 m (the UAV had levelled off).
  Eigen::Matrix3d unconstrained_translation_ = Eigen::Matrix3d::Zero();
  double last_stamp_ = 0;
  std::size_t scans_ = 0;
  ScanFeatures last_features_;
  /// The last scan's features, one KD-tree per ring (LOAM finds a line's or plane's second and
  /// third points on nearby rings), each with its points' indices in the whole feature cloud.
  struct RingTrees {
    std::vector<PointKdTree> trees;
    std::vector<std::vector<std::uint32_t>> index;
    PointKdTree all;
    void build(const FeatureCloud& cloud);
    /// Nearest point of ring r other than `skip`; returns the cloud index or -1.
    int nearestInRing(std::size_t r, const Eigen::Vector3f& x, float max_sq, std::uint32_t skip, float& d2) const;
  };
  RingTrees last_edges_, last_planes_;
  FeatureMap edge_map_, plane_map_;
  std::vector<Eigen::Vector3f> registered_;
};

}  // namespace brigade::odometry
