#pragma once
// Map-based Monte Carlo localization as a Bus node, as it runs on the robot: the LOAM node's
// <robot>/odom and <robot>/lidar/registered (its deskewed scan, taken back into base_link with
// the odometry pose of the same stamp), <robot>/imu (roll, pitch, compass yaw), <robot>/altitude
// and <robot>/gps/fix in; <robot>/pose (msgs::Pose in map, with covariance and health) and
// <robot>/map_to_odom (the correction from the odometry frame to the map) out after each filter
// update, when the onboard computer would have finished it (ComputeStage).

#include <deque>
#include <optional>
#include <string>

#include "brigade/comm/bus.hpp"
#include "brigade/comm/compute_stage.hpp"
#include "brigade/core/geodesy.hpp"
#include "brigade/localization/localizer.hpp"
#include "brigade/map/prior_map_calibration.hpp"
#include "brigade/msgs/msgs.hpp"
#include "brigade/robot/onboard_config.hpp"

namespace brigade::robot {

struct LocalizationNodeStatistics {
  std::uint64_t steps = 0, updates = 0, gps_used = 0, gps_rejected = 0, relocalizations = 0;
  double total_ms = 0;  ///< wall time in the filter (measured, not simulated)
  std::optional<localization::Estimate> last;
};

class LocalizationNode {
 public:
  /// `map` and `grid` (the prior map and its likelihood grid) must outlive the node. The filter
  /// starts around the surveyed `start_pose`.
  LocalizationNode(comm::Bus& bus, std::string robot, const OnboardConfig& config, const map::VoxelGrid& map,
                   const map::LikelihoodGrid& grid, const map::PriorMapCalibration& calibration, const GeoPoint& datum,
                   const Pose3& start_pose, const RandomStream& filter_stream, const RandomStream& latency_stream);

  const LocalizationNodeStatistics& statistics() const { return stats_; }

 private:
  void onRegistered(const msgs::PointCloud& registered);

  comm::Bus* bus_;
  std::string robot_;
  map::PriorMapCalibration calibration_;
  LocalTangentPlane enu_;
  Pose3 imu_mounting_;
  localization::Localizer filter_;
  comm::ComputeStage compute_;
  std::deque<msgs::Odometry> odometry_;  ///< the last second, to pair with registered scans
  std::optional<msgs::Imu> imu_;
  std::optional<msgs::Altitude> altitude_;
  std::optional<msgs::GpsFix> gps_;
  LocalizationNodeStatistics stats_;
  std::vector<comm::Subscription> subscriptions_;
};

}  // namespace brigade::robot
