#include "brigade/control/uav_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace brigade::control {

void UavTracker::setPath(std::vector<Eigen::Vector3d> path, std::optional<double> heading, bool hold_heading) {
  hold_heading_ = hold_heading;
  path_ = std::move(path);
  heading_ = heading;
  progress_ = 0;
}

TrackerOutput UavTracker::compute(const Pose3& pose, double dt, Time stamp) {
  TrackerOutput out;
  out.command.header = {stamp, "map"};
  const Eigen::Vector3d p = pose.translation();
  const double yaw = yawOf(pose);
  auto turnTo = [&](double desired) {
    return std::clamp(params_.yaw_gain * angleDifference(desired, yaw), -params_.max_yaw_rate_rad_s, params_.max_yaw_rate_rad_s);
  };
  if (path_.empty()) {
    last_.setZero();
    return out;
  }
  const Eigen::Vector3d goal = path_.back();
  const double to_goal = (goal - p).norm();
  Eigen::Vector3d desired = Eigen::Vector3d::Zero();
  if (to_goal <= params_.goal_tolerance_m) {
    out.status = TrackingStatus::GoalReached;
    out.target = goal;
  } else {
    out.status = TrackingStatus::Tracking;
    const PathPosition at = closestOnPath(path_, p, progress_);
    progress_ = at.segment;
    out.cross_track_m = at.distance_m;
    out.target = pointAlong(path_, at, params_.lookahead_m);
    // Saturated proportional control per axis; the carrot keeps the speed up along the path and
    // the goal term brings it down to stop there (v^2 <= 2 a d: the trapezoid's ramp down).
    const Eigen::Vector3d error = out.target - p;
    const double stop_speed = std::sqrt(2.0 * params_.max_acceleration_m_s2 * std::max(0.0, to_goal - 0.5 * params_.goal_tolerance_m));
    for (int i = 0; i < 3; ++i) {
      const double horizontal_limit = speed_limit_ ? std::min(*speed_limit_, params_.max_horizontal_m_s) : params_.max_horizontal_m_s;
      const double limit = std::min(i < 2 ? horizontal_limit : params_.max_vertical_m_s, stop_speed);
      desired[i] = std::clamp(params_.gain_1_s * error[i], -limit, limit);
    }
  }
  // The ramp up: each axis changes by at most a * dt per call.
  const double step = params_.max_acceleration_m_s2 * std::max(dt, 0.0);
  for (int i = 0; i < 3; ++i) last_[i] += std::clamp(desired[i] - last_[i], -step, step);
  if (out.status == TrackingStatus::GoalReached) last_.setZero();
  out.command.linear = last_;
  const Eigen::Vector2d horizontal = last_.head<2>();
  if (heading_ && (!params_.face_travel || hold_heading_ || out.status == TrackingStatus::GoalReached || horizontal.norm() < 0.3)) {
    out.command.yaw_rate = turnTo(*heading_);
  } else if (params_.face_travel && horizontal.norm() >= 0.3) {
    out.command.yaw_rate = turnTo(std::atan2(horizontal.y(), horizontal.x()));
  }
  return out;
}

}  // namespace brigade::control
