#include "brigade/robot/odometry_node.hpp"

#include <limits>

namespace brigade::robot {

OdometryNode::OdometryNode(comm::Bus& bus, std::string robot, const OnboardConfig& config, const Pose3& start_pose,
                           const RandomStream& latency_stream)
    : bus_(&bus),
      robot_(std::move(robot)),
      imu_mounting_(config.imu.pose()),
      odometry_(config.odometry, config.lidar.pose(), start_pose),
      compute_(bus, config.odometry_compute, latency_stream),
      use_gyro_(config.odometry_uses_gyro) {
  scan_sub_ = bus.subscribe<msgs::PointCloud>(robot_ + "/lidar/points", [this](const msgs::PointCloud& m) { onScan(m); });
  imu_sub_ = bus.subscribe<msgs::Imu>(robot_ + "/imu", [this](const msgs::Imu& m) {
    // The body's orientation and rates from the sensor's: R_world_body = R_world_imu * R_imu_body.
    const Eigen::Matrix3d R = imu_mounting_.linear();
    imu_.push_back({m.header.stamp.seconds(), Eigen::Quaterniond(m.orientation.toRotationMatrix() * R.transpose()),
                    R * m.angular_velocity});
    while (imu_.size() > 2 && imu_.back().t - imu_.front().t > 2.0) imu_.pop_front();
  });
}

std::optional<Eigen::Matrix3d> OdometryNode::integrateGyro(double from, double to) const {
  if (imu_.empty() || imu_.front().t > from || to <= from) return std::nullopt;
  // A sample's rate is the mean since the previous sample (an IMU reports what it integrated),
  // so it covers (t_i-1, t_i]; past the last sample its rate is held.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (std::size_t i = 0; i <= imu_.size(); ++i) {
    const double lo = i == 0 ? -std::numeric_limits<double>::infinity() : imu_[i - 1].t;
    const double hi = i < imu_.size() ? imu_[i].t : std::numeric_limits<double>::infinity();
    const double a = std::max(from, lo), b = std::min(to, hi);
    if (b <= a) continue;
    const Eigen::Vector3d w = imu_[std::min(i, imu_.size() - 1)].rate * (b - a);
    if (w.norm() > 0) R = R * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  }
  return R;
}

std::optional<Eigen::Quaterniond> OdometryNode::orientationAt(double t) const {
  if (imu_.empty()) return std::nullopt;
  const ImuSample* best = &imu_.front();
  for (const auto& s : imu_)
    if (std::abs(s.t - t) < std::abs(best->t - t)) best = &s;
  return best->orientation;
}

void OdometryNode::onScan(const msgs::PointCloud& scan) {
  const double stamp_s = scan.header.stamp.seconds();
  odometry::ImuInput imu;
  imu.orientation = orientationAt(stamp_s);
  if (use_gyro_ && last_scan_stamp_ >= 0) imu.since_last_scan = integrateGyro(last_scan_stamp_, stamp_s);
  double sweep = 0;
  for (float t : scan.time) sweep = std::max(sweep, static_cast<double>(t));
  if (use_gyro_ && sweep > 0) {
    imu.sweep_s = sweep;
    imu.over_sweep = integrateGyro(stamp_s, stamp_s + sweep);
  }
  last_scan_stamp_ = stamp_s;
  const auto est = odometry_.process(scan, stamp_s, imu);
  ++stats_.scans;
  stats_.unreliable += !est.reliable;
  stats_.total_ms += est.total_ms;
  stats_.extract_ms += est.extract_ms;
  stats_.scan_to_scan_ms += est.scan_to_scan_ms;
  stats_.mapping_ms += est.mapping_ms;
  stats_.ms_per_scan.push_back(est.total_ms);
  stats_.last = est;

  // The pose at the sweep's end (as A-LOAM's odometry), from the sweep-start estimate and its
  // velocity: every consumer takes the latest odometry as the pose now, and the sweep-start pose
  // is a whole sweep older than that (trial1 full: the M600's blanket servo chased a pose 125 ms
  // old, and hovered 40 s over the fire where the simulated odometry's took 11 s).
  const double span = sweep > 0 ? sweep : 0.1;
  Pose3 end = est.pose;
  end.translation() += est.pose.linear() * (est.linear_velocity * span);
  const Eigen::Vector3d turn = est.angular_velocity * span;
  if (imu.over_sweep)  // the gyro measured the sweep's rotation; the velocity is the last sweep's
    end.linear() = est.pose.linear() * *imu.over_sweep;
  else if (turn.norm() > 0)
    end.linear() = est.pose.linear() * Eigen::AngleAxisd(turn.norm(), turn.normalized()).toRotationMatrix();
  const Time end_stamp = scan.header.stamp + secondsToDuration(span);

  msgs::Odometry odom;
  odom.header.stamp = end_stamp;
  odom.header.frame_id = "map";
  odom.child_frame_id = robot_ + "/base_link";
  odom.pose = end;
  odom.linear_velocity = est.linear_velocity;
  odom.angular_velocity = est.angular_velocity;
  odom.reliable = est.reliable;
  // A nominal LOAM covariance, inflated where a direction went unmeasured.
  const double sp = est.reliable ? 0.02 : 1.0, sr = est.reliable ? 0.002 : 0.1;
  odom.covariance.diagonal() << sp * sp, sp * sp, sp * sp, sr * sr, sr * sr, sr * sr;

  msgs::PointCloud registered;
  registered.header.stamp = end_stamp;  // MCL pairs it with the odometry of the same stamp
  registered.header.frame_id = "map";
  registered.points = odometry_.registeredScan();

  comm::Bus* bus = bus_;
  const std::string robot = robot_;
  compute_.runWhenDone([bus, robot, odom = std::move(odom), registered = std::move(registered)]() mutable {
    bus->publish(robot + "/odom", std::move(odom));
    bus->publish(robot + "/lidar/registered", std::move(registered));
  });
}

}  // namespace brigade::robot
