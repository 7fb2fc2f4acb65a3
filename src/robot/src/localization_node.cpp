#include "brigade/robot/localization_node.hpp"

#include <chrono>
#include <cmath>

namespace brigade::robot {

namespace {
localization::LocalizerParams filterParams(const OnboardConfig& config) {
  localization::LocalizerParams p = config.localization;
  if (config.kind == "ugv") p.ugv = true;  // a ground robot: tiny z dispersion, no altimeter
  return p;
}
constexpr double kSensorMaxAge = 0.5;     ///< older altitude or GPS readings are not used [s]
constexpr double kOdometryKeep = 2.0;     ///< odometry history kept for pairing [s]
constexpr std::size_t kMaxPending = 3;    ///< raw scans waiting for odometry (older are dropped)
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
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
      lidar_mounting_(config.lidar.pose()),
      altimeter_height_m_(config.altimeter.offset.z()),
      raw_scans_(config.odometry_source == "simulated"),
      params_(filterParams(config)),
      filter_(map, grid, params_, filter_stream),
      compute_(bus, config.localization_compute, latency_stream) {
  filter_.initialize({start_pose.translation().x(), start_pose.translation().y(), start_pose.translation().z(), yawOf(start_pose)},
                     {0.1, 0.1, 0.05, 0.02});
  subscriptions_.push_back(bus.subscribe<msgs::Odometry>(robot_ + "/odom", [this](const msgs::Odometry& m) { onOdometry(m); }));
  if (raw_scans_) {
    subscriptions_.push_back(bus.subscribe<msgs::PointCloud>(robot_ + "/lidar/points", [this](const msgs::PointCloud& m) {
      pending_.push_back(m);
      while (pending_.size() > kMaxPending) pending_.pop_front(), ++stats_.scans_dropped;
      processPendingScans();
    }));
  } else {
    subscriptions_.push_back(bus.subscribe<msgs::PointCloud>(robot_ + "/lidar/registered", [this](const msgs::PointCloud& m) { onRegistered(m); }));
  }
  subscriptions_.push_back(bus.subscribe<msgs::Imu>(robot_ + "/imu", [this](const msgs::Imu& m) {
    imu_ = m;
    imu_->orientation = Eigen::Quaterniond(m.orientation.toRotationMatrix() * imu_mounting_.linear().transpose());
  }));
  subscriptions_.push_back(bus.subscribe<msgs::Altitude>(robot_ + "/altitude", [this](const msgs::Altitude& m) { altitude_ = m; }));
  subscriptions_.push_back(bus.subscribe<msgs::GpsFix>(robot_ + "/gps/fix", [this](const msgs::GpsFix& m) { gps_ = m; }));
}

void LocalizationNode::onOdometry(const msgs::Odometry& m) {
  odometry_.push_back(m);
  odometry_unreliable_ |= !m.reliable;
  while (odometry_.size() > 2 && (m.header.stamp - odometry_.front().header.stamp) > secondsToDuration(kOdometryKeep)) odometry_.pop_front();
  if (raw_scans_) processPendingScans();
}

std::optional<Pose3> LocalizationNode::odometryAt(double t) const {
  if (odometry_.empty() || t < odometry_.front().header.stamp.seconds() || t > odometry_.back().header.stamp.seconds()) return std::nullopt;
  for (std::size_t i = 1; i < odometry_.size(); ++i) {
    const double b = odometry_[i].header.stamp.seconds();
    if (b < t) continue;
    const double a = odometry_[i - 1].header.stamp.seconds();
    const double f = b > a ? (t - a) / (b - a) : 1.0;
    const Pose3& pa = odometry_[i - 1].pose;
    const Pose3& pb = odometry_[i].pose;
    return makePose(pa.translation() + f * (pb.translation() - pa.translation()),
                    Eigen::Quaterniond(pa.linear()).slerp(f, Eigen::Quaterniond(pb.linear())));
  }
  return odometry_.back().pose;  // t is the last stamp
}

void LocalizationNode::processPendingScans() {
  while (!pending_.empty() && !odometry_.empty()) {
    const msgs::PointCloud& raw = pending_.front();
    const double start_s = raw.header.stamp.seconds();
    double sweep = 0;
    for (float t : raw.time) sweep = std::max(sweep, static_cast<double>(t));
    const double end_s = start_s + sweep;
    if (odometry_.back().header.stamp.seconds() < end_s) return;  // wait for the odometry past the sweep
    const auto t0 = Clock::now();
    const auto end_pose = odometryAt(end_s);
    if (!end_pose || !odometryAt(start_s)) {  // from before the odometry's history
      pending_.pop_front();
      ++stats_.scans_dropped;
      continue;
    }
    // Each point from the lidar's pose at its own time into base_link at the sweep's end.
    msgs::PointCloud scan;
    scan.header = {Time::fromSeconds(end_s), "base_link"};
    scan.points.reserve(raw.size());
    const Pose3 base_from_odom = end_pose->inverse();
    const bool timed = raw.hasTime();
    double at = -1;
    Pose3 to_base = base_from_odom * lidar_mounting_;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (timed && raw.time[i] != at) {  // points come column by column: one pose per column
        at = raw.time[i];
        to_base = base_from_odom * *odometryAt(start_s + at) * lidar_mounting_;
      }
      scan.points.push_back((to_base * raw.points[i].cast<double>()).cast<float>());
    }
    stats_.deskew_ms += msSince(t0);
    const Time stamp = scan.header.stamp;
    step(scan, *end_pose, stamp, 0.0);
    pending_.pop_front();
  }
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
  const auto t0 = Clock::now();
  // The deskewed scan back in base_link.
  msgs::PointCloud scan;
  scan.header = {registered.header.stamp, "base_link"};
  const Pose3 base_from_map = odom->pose.inverse();
  scan.points.reserve(registered.size());
  for (const auto& p : registered.points) scan.points.push_back((base_from_map * p.cast<double>()).cast<float>());
  const Pose3 odom_pose = odom->pose;
  step(scan, odom_pose, registered.header.stamp, msSince(t0));
}

void LocalizationNode::step(const msgs::PointCloud& scan, const Pose3& odom, Time stamp, double wall_ms_before) {
  const auto t0 = Clock::now();
  const double now_s = stamp.seconds();
  localization::StepInput in;
  in.odom = odom;
  in.odom_reliable = !odometry_unreliable_;
  in.scan = &scan;
  in.time_s = now_s;
  // Roll and pitch of the odometry pose itself: the scan was levelled with it.
  const RollPitchYaw rpy = rollPitchYawOf(odom.linear());
  in.roll = rpy.roll;
  in.pitch = rpy.pitch;
  if (imu_ && params_.use_compass) in.compass_yaw = wrapAngle(yawOf(imu_->orientation.toRotationMatrix()) + calibration_.compass_offset_rad);
  // An altimeter out of range (nothing below within its reach, or a bad echo) reports no finite
  // range: that update goes without it instead of ending the robot's localization.
  if (altitude_ && params_.use_altimeter && std::abs(altitude_->header.stamp.seconds() - now_s) < kSensorMaxAge &&
      std::isfinite(altitude_->height_m) && altitude_->height_m >= 0)
    in.altitude_m = std::max(0.0, altitude_->height_m - altimeter_height_m_);  // base_link's height
  if (gps_ && params_.use_gps && gps_->status != msgs::GpsFix::Status::NoFix &&
      std::abs(gps_->header.stamp.seconds() - now_s) < kSensorMaxAge) {
    const Eigen::Vector3d e = enu_.toEnu({gps_->latitude_deg, gps_->longitude_deg, gps_->altitude_m});
    in.gps_xy = calibration_.gpsToMap(e.head<2>());
    in.gps_sigma_m = calibration_.gps_sigma_m;
  }
  const auto report = filter_.step(in);
  const double ms = msSince(t0);
  ++stats_.steps;
  stats_.total_ms += wall_ms_before + ms;
  if (!report.updated) return;
  odometry_unreliable_ = false;
  ++stats_.updates;
  stats_.update_ms += ms;
  stats_.gps_used += report.gps_used;
  stats_.gps_rejected += report.gps_rejected;
  stats_.relocalizations += report.relocalized;
  stats_.last = filter_.estimate();

  msgs::Pose pose = filter_.poseMessage(stamp);
  msgs::Pose map_to_odom;
  map_to_odom.header = {stamp, "map"};
  map_to_odom.pose = pose.pose * yawOnly(odom).inverse();  // the filter's 4 DoF against the odometry's
  map_to_odom.health = pose.health;
  comm::Bus* bus = bus_;
  const std::string robot = robot_;
  compute_.runWhenDone([bus, robot, pose = std::move(pose), map_to_odom = std::move(map_to_odom)]() mutable {
    bus->publish(robot + "/pose", std::move(pose));
    bus->publish(robot + "/map_to_odom", std::move(map_to_odom));
  });
}

}  // namespace brigade::robot
