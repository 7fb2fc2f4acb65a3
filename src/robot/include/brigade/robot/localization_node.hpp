#pragma once
// Map-based Monte Carlo localization as a Bus node, as it runs on the robot: <robot>/odom,
// a scan, <robot>/imu (roll, pitch, compass yaw), <robot>/altitude and <robot>/gps/fix in;
// <robot>/pose (msgs::Pose in map, with covariance and health) and <robot>/map_to_odom (the
// correction from the odometry frame to the map) out after each filter update, when the onboard
// computer would have finished it (ComputeStage). The scan depends on `odometry_source`:
// - loam: LOAM's <robot>/lidar/registered (its deskewed scan, taken back into base_link with the
//   odometry pose of the same stamp);
// - simulated (no LOAM on board): the raw <robot>/lidar/points (lidar frame), taken to base_link
//   with the onboard lidar mounting and deskewed to the sweep's end with the odometry poses
//   interpolated at each point's time. A scan waits for the odometry past its sweep's end (at
//   most one odometry period), since a 2 m/s UAV moves 0.2 m during a sweep.

#include <deque>
#include <optional>
#include <vector>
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
  double total_ms = 0;   ///< wall time in the filter (measured, not simulated)
  double update_ms = 0;  ///< of which in steps that updated (predict, weigh, resample)
  double deskew_ms = 0;  ///< wall time taking raw scans to base_link (odometry_source: simulated)
  std::uint64_t scans_dropped = 0;  ///< raw scans without odometry over their sweep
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
  /// Results dropped because the onboard computer fell too far behind (ComputeStage's backlog).
  std::uint64_t droppedResults() const { return compute_.dropped(); }

 private:
  void onRegistered(const msgs::PointCloud& registered);
  void onOdometry(const msgs::Odometry& odom);
  /// Raw scans whose sweep the odometry now covers, deskewed into base_link and filtered.
  void processPendingScans();
  /// The odometry pose at `t`, interpolated between the bracketing messages.
  std::optional<Pose3> odometryAt(double t) const;
  /// One filter step on a scan in base_link at `stamp`, with the odometry pose of that time.
  void step(const msgs::PointCloud& scan, const Pose3& odom, Time stamp, double wall_ms_before);

  comm::Bus* bus_;
  std::string robot_;
  map::PriorMapCalibration calibration_;
  LocalTangentPlane enu_;
  Pose3 imu_mounting_;
  Pose3 lidar_mounting_;
  double altimeter_height_m_ = 0;  ///< the altimeter above base_link
  bool raw_scans_ = false;  ///< odometry_source simulated: the raw sweep, not LOAM's
  localization::LocalizerParams params_;
  localization::Localizer filter_;
  comm::ComputeStage compute_;
  std::deque<msgs::Odometry> odometry_;  ///< the last two seconds, to pair with scans
  std::deque<msgs::PointCloud> pending_;  ///< raw scans waiting for the odometry past their end
  bool odometry_unreliable_ = false;  ///< a degenerate odometry estimate since the last update
  std::optional<msgs::Imu> imu_;
  std::optional<msgs::Altitude> altitude_;
  std::optional<msgs::GpsFix> gps_;
  LocalizationNodeStatistics stats_;
  std::vector<comm::Subscription> subscriptions_;
};

}  // namespace brigade::robot
