#include "brigade/control/uav_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace brigade::control {

void UavTracker::setPath(std::vector<Eigen::Vector3d> path, std::optional<double> heading, bool hold_heading) {
  hold_heading_ = hold_heading;
  path_ = std::move(path);
  heading_ = heading;
  progress_ = 0;
}

Eigen::Vector3d UavTracker::carrot(const Eigen::Vector3d& p, const PathPosition& at) const {
  return chordLimitedLookahead(path_, p, at, params_.lookahead_m, params_.max_chord_deviation_m);
}

double UavTracker::profileSpeed(const PathPosition& at) const {
  const double a = params_.max_acceleration_m_s2;
  const double remaining = std::max(0.0, pathLength(path_) - at.along_m);
  double speed = std::sqrt(2.0 * a * std::max(0.0, remaining - 0.5 * params_.goal_tolerance_m));
  // Sharp vertices ahead (within the distance it takes to stop from top speed).
  const double horizon = params_.max_horizontal_m_s * params_.max_horizontal_m_s / (2.0 * a) + params_.lookahead_m;
  double along = 0;
  Eigen::Vector3d prev = at.closest;
  for (std::size_t i = at.segment + 1; i + 1 < path_.size() && along < horizon; ++i) {
    along += (path_[i] - prev).norm();
    prev = path_[i];
    const Eigen::Vector3d in = path_[i] - path_[i - 1], out = path_[i + 1] - path_[i];
    if (in.norm() < 1e-6 || out.norm() < 1e-6) continue;
    const double cos_turn = std::clamp(in.normalized().dot(out.normalized()), -1.0, 1.0);
    if (cos_turn > std::cos(0.35)) continue;  // under 20 degrees: not a corner
    // A right angle at corner_speed_m_s, gentler turns proportionally faster, sharper slower.
    const double corner = params_.corner_speed_m_s * std::max(0.3, std::min(3.0, (1.0 + cos_turn) / 1.0));
    speed = std::min(speed, std::sqrt(corner * corner + 2.0 * a * along));
  }
  return speed;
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
    out.target = carrot(p, at);
    // Proportional control towards the carrot, saturated per axis (horizontal and vertical
    // limits, and the trapezoid's ramp down before corners and the goal: v^2 <= v_c^2 + 2 a d)
    // by one common factor, so that each part keeps its direction. The error splits at the closest point: along the path (closest -> carrot) it is limited
    // by the speed limit and the profile; back onto the path (robot -> closest) only by the
    // axis limits, so that a slow sweep or a corner does not leave a gust unopposed.
    const double profile = std::min(profileSpeed(at), std::sqrt(2.0 * params_.max_acceleration_m_s2 * std::max(0.0, to_goal - 0.5 * params_.goal_tolerance_m)));
    const double horizontal_limit = speed_limit_ ? std::min(*speed_limit_, params_.max_horizontal_m_s) : params_.max_horizontal_m_s;
    auto saturate = [&](Eigen::Vector3d v, double horizontal, double vertical) {
      double scale = 1.0;
      for (int i = 0; i < 3; ++i) {
        const double limit = i < 2 ? horizontal : vertical;
        if (std::abs(v[i]) > limit) scale = std::min(scale, limit / std::abs(v[i]));
      }
      return Eigen::Vector3d(v * scale);
    };
    const Eigen::Vector3d along = saturate(params_.gain_1_s * (out.target - at.closest), std::min(horizontal_limit, profile),
                                           std::min(params_.max_vertical_m_s, profile));
    const Eigen::Vector3d off = at.closest - p;
    integral_ += params_.cross_track_gain_1_s * params_.cross_track_integral_1_s * off * std::clamp(dt, 0.0, 0.5);
    if (integral_.norm() > params_.cross_track_integral_max_m_s) integral_ *= params_.cross_track_integral_max_m_s / integral_.norm();
    // On a leg with a speed limit (a sweep) only across the path: along it the integral (after a
    // corner, what was across) pushed the UAV past the limit, and a sweep at 0.6 m/s went by its
    // fire too fast to confirm it (grand seed 6). Elsewhere the whole of it: the gust it stands
    // for is in map axes, and taking the part along the path away at a corner let a gust push an
    // M600 into the tower's corner (default seeds 7 and 17).
    Eigen::Vector3d across = integral_;
    if (speed_limit_ && at.segment + 1 < path_.size()) {
      const Eigen::Vector3d tangent = path_[at.segment + 1] - path_[at.segment];
      if (tangent.norm() > 1e-6) across -= tangent.normalized() * tangent.normalized().dot(across);
    }
    const Eigen::Vector3d back = params_.cross_track_gain_1_s * off + across;
    desired = saturate(along + back, params_.max_horizontal_m_s, params_.max_vertical_m_s);
  }
  // The ramp: the command changes by at most a * dt per call (as one vector, keeping its
  // direction of change), faster when it slows down or turns away from the current one.
  const bool braking = desired.dot(last_) < last_.squaredNorm();
  const double step = (braking ? std::max(params_.max_braking_m_s2, params_.max_acceleration_m_s2) : params_.max_acceleration_m_s2) * std::max(dt, 0.0);
  const Eigen::Vector3d change = desired - last_;
  last_ += change.norm() > step ? Eigen::Vector3d(change * (step / change.norm())) : change;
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
