#pragma once
// The LIDAR odometry as a Bus node, as it runs on the robot: <robot>/lidar/points and
// <robot>/imu in; <robot>/odom (Odometry, frame map, child base_link) and
// <robot>/lidar/registered (the deskewed scan in the map frame) out at the LIDAR rate, each
// result leaving when the onboard computer would have finished it (ComputeStage).

#include <deque>
#include <optional>
#include <string>

#include "brigade/comm/bus.hpp"
#include "brigade/comm/compute_stage.hpp"
#include "brigade/msgs/msgs.hpp"
#include "brigade/odometry/lidar_odometry.hpp"
#include "brigade/robot/onboard_config.hpp"

namespace brigade::robot {

struct OdometryNodeStatistics {
  std::uint64_t scans = 0;
  std::uint64_t unreliable = 0;
  double total_ms = 0;   ///< wall time spent in the algorithm (measured, not simulated)
  double extract_ms = 0, scan_to_scan_ms = 0, mapping_ms = 0;  ///< the stages' shares of it
  std::vector<double> ms_per_scan;
  odometry::OdometryEstimate last;  ///< the latest estimate with its diagnostics
};

class OdometryNode {
 public:
  OdometryNode(comm::Bus& bus, std::string robot, const OnboardConfig& config, const Pose3& start_pose,
               const RandomStream& latency_stream);

  const OdometryNodeStatistics& statistics() const { return stats_; }
  const odometry::LidarOdometry& odometry() const { return odometry_; }
  /// Results dropped because the onboard computer fell too far behind (ComputeStage's backlog).
  std::uint64_t droppedResults() const { return compute_.dropped(); }

 private:
  void onScan(const msgs::PointCloud& scan);
  /// The gyro's body rotation over [from, to] (rates held between messages), if covered.
  std::optional<Eigen::Matrix3d> integrateGyro(double from, double to) const;
  std::optional<Eigen::Quaterniond> orientationAt(double t) const;
  comm::Bus* bus_;
  std::string robot_;
  Pose3 imu_mounting_;
  odometry::LidarOdometry odometry_;
  comm::ComputeStage compute_;
  struct ImuSample {
    double t;
    Eigen::Quaterniond orientation;  ///< body in the world
    Eigen::Vector3d rate;            ///< body frame [rad/s]
  };
  std::deque<ImuSample> imu_;          ///< the last two seconds
  double last_scan_stamp_ = -1;
  bool use_gyro_ = true;
  OdometryNodeStatistics stats_;
  comm::Subscription scan_sub_, imu_sub_;
};

}  // namespace brigade::robot
