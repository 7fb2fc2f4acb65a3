#include "brigade/control/pure_pursuit.hpp"

#include <algorithm>
#include <cmath>

namespace brigade::control {

void PurePursuit::setPath(std::vector<Eigen::Vector3d> path) {
  path_ = std::move(path);
  progress_ = 0;
}

TrackerOutput PurePursuit::compute(const Pose3& pose, Time stamp) {
  TrackerOutput out;
  out.command.header = {stamp, "base_link"};
  if (path_.empty()) return out;
  const Eigen::Vector3d p = pose.translation();
  const Eigen::Vector3d goal = path_.back();
  const double to_goal = (goal - p).head<2>().norm();
  if (to_goal <= params_.goal_tolerance_m) {
    out.status = TrackingStatus::GoalReached;
    out.target = goal;
    return out;
  }
  out.status = TrackingStatus::Tracking;
  const PathPosition at = closestOnPath(path_, p, progress_, true);
  progress_ = at.segment;
  out.cross_track_m = at.distance_m;
  out.target = pointAlong(path_, at, params_.lookahead_m);
  // The look-ahead point in the robot frame; its bearing is the heading change.
  const Eigen::Vector3d local = pose.inverse() * out.target;
  const double heading_change = std::atan2(local.y(), local.x());
  out.command.yaw_rate = std::clamp(params_.heading_gain * heading_change, -params_.max_yaw_rate_rad_s, params_.max_yaw_rate_rad_s);
  double speed = 0.0;
  if (std::abs(heading_change) < params_.rotate_in_place_rad) {
    speed = params_.max_speed_m_s * std::cos(heading_change);
    if (params_.slow_down_radius_m > 0) speed *= std::min(1.0, to_goal / params_.slow_down_radius_m);
    speed = std::clamp(speed, params_.min_speed_m_s, params_.max_speed_m_s);
  }
  out.command.linear = Eigen::Vector3d(speed, 0, 0);
  return out;
}

}  // namespace brigade::control
