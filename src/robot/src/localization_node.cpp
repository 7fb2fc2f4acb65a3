#include "brigade/robot/localization_node.hpp"

#include <chrono>

namespace brigade::robot {

namespace {
localization::LocalizerParams filterParams(const OnboardConfig& config) {
  localization::LocalizerParams p = config.localization;
  if (config.kind == "ugv") p.ugv = true;  // a ground robot: tiny z dispersion, no altimeter
  return p;
}
constexpr double kSensorMaxAge = 0.5;  ///< older altitude or GPS readings are not used [s]
}  // namespace

LocalizationNode::LocalizationNode(comm::Bus& bus, std::string robot, const OnboardConfig& config, const map::VoxelGrid& map,
                                   const map::LikelihoodGrid& grid, const map::PriorMapCalibration& calibration,
                                   const GeoPoint& datum, const Pose3& start_pose, const RandomStream& filter_stream,
                                   const RandomStream& latency_stream)
    : bus_(&bus),
      robot_(std::move(robot)),
      calibration_(calibration),
      enu_(datum),
      imu_mounting_(config.imu.pose()),
      filter_(map, grid, filterParams(config), filter_stream),
      compute_(bus, config.localization_compute, latency_stream) {
  filter_.initialize({start_pose.translation().x(), start_pose.translation().y(), start_pose.translation().z(), yawOf(start_pose)},
                     {0.1, 0.1, 0.05, 0.02});
  subscriptions_.push_back(bus.subscribe<msgs::Odometry>(robot_ + "/odom", [this](const msgs::Odometry& m) {
    odometry_.push_back(m);
    while (odometry_.size() > 1 && (m.header.stamp - odometry_.front().header.stamp) > std::chrono::seconds(1)) odometry_.pop_front();
  }));
  subscriptions_.push_back(bus.subscribe<msgs::PointCloud>(robot_ + "/lidar/registered", [this](const msgs::PointCloud& m) { onRegistered(m); }));
  subscriptions_.push_back(bus.subscribe<msgs::Imu>(robot_ + "/imu", [this](const msgs::Imu& m) {
    imu_ = m;
    imu_->orientation = Eigen::Quaterniond(m.orientation.toRotationMatrix() * imu_mounting_.linear().transpose());
  }));
  subscriptions_.push_back(bus.subscribe<msgs::Altitude>(robot_ + "/altitude", [this](const msgs::Altitude& m) { altitude_ = m; }));
  subscriptions_.push_back(bus.subscribe<msgs::GpsFix>(robot_ + "/gps/fix", [this](const msgs::GpsFix& m) { gps_ = m; }));
}

void LocalizationNode::onRegistered(const msgs::PointCloud& registered) {
  // The odometry pose the scan was registered with: the same stamp.
  const msgs::Odometry* odom = nullptr;
  for (auto it = odometry_.rbegin(); it != odometry_.rend(); ++it)
    if (it->header.stamp == registered.header.stamp) {
      odom = &*it;
      break;
    }
  if (!odom) return;
  const auto t0 = std::chrono::steady_clock::now();
  const Time stamp = registered.header.stamp;
  const double now_s = stamp.seconds();
  // The deskewed scan back in base_link.
  msgs::PointCloud scan;
  scan.header = {stamp, "base_link"};
  const Pose3 base_from_map = odom->pose.inverse();
  scan.points.reserve(registered.size());
  for (const auto& p : registered.points) scan.points.push_back((base_from_map * p.cast<double>()).cast<float>());

  localization::StepInput in;
  in.odom = odom->pose;
  in.scan = &scan;
  in.time_s = now_s;
  // Roll and pitch of the odometry pose itself: the scan was levelled with it.
  const RollPitchYaw rpy = rollPitchYawOf(odom->pose.linear());
  in.roll = rpy.roll;
  in.pitch = rpy.pitch;
  if (imu_) in.compass_yaw = wrapAngle(yawOf(imu_->orientation.toRotationMatrix()) + calibration_.compass_offset_rad);
  if (altitude_ && std::abs(altitude_->header.stamp.seconds() - now_s) < kSensorMaxAge) in.altitude_m = altitude_->height_m;
  if (gps_ && gps_->status != msgs::GpsFix::Status::NoFix && std::abs(gps_->header.stamp.seconds() - now_s) < kSensorMaxAge) {
    const Eigen::Vector3d e = enu_.toEnu({gps_->latitude_deg, gps_->longitude_deg, gps_->altitude_m});
    in.gps_xy = calibration_.gpsToMap(e.head<2>());
    in.gps_sigma_m = calibration_.gps_sigma_m;
  }
  const auto report = filter_.step(in);
  ++stats_.steps;
  stats_.total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!report.updated) return;
  ++stats_.updates;
  stats_.gps_used += report.gps_used;
  stats_.gps_rejected += report.gps_rejected;
  stats_.relocalizations += report.relocalized;
  stats_.last = filter_.estimate();

  msgs::Pose pose = filter_.poseMessage(stamp);
  msgs::Pose map_to_odom;
  map_to_odom.header = {stamp, "map"};
  map_to_odom.pose = pose.pose * yawOnly(odom->pose).inverse();  // the filter's 4 DoF against the odometry's
  map_to_odom.health = pose.health;
  comm::Bus* bus = bus_;
  const std::string robot = robot_;
  compute_.runWhenDone([bus, robot, pose = std::move(pose), map_to_odom = std::move(map_to_odom)]() mutable {
    bus->publish(robot + "/pose", std::move(pose));
    bus->publish(robot + "/map_to_odom", std::move(map_to_odom));
  });
}

}  // namespace brigade::robot
