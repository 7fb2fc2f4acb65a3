#include "brigade/control/pure_pursuit.hpp"

#include <algorithm>
#include <cmath>

namespace brigade::control {

namespace {
double distanceToSegment(Eigen::Vector3d q, Eigen::Vector3d a, Eigen::Vector3d b, bool planar) {
  if (planar) q.z() = a.z() = b.z() = 0;
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - q).norm();
}
}  // namespace

Eigen::Vector3d chordLimitedLookahead(const std::vector<Eigen::Vector3d>& path, const Eigen::Vector3d& p, const PathPosition& at, double lookahead_m,
                                      double max_deviation_m, bool planar) {
  const auto ahead = verticesAhead(path, at, lookahead_m);
  double length = lookahead_m;
  for (;;) {
    const Eigen::Vector3d c = pointAlong(path, at, length);
    double worst = 0;
    double last_vertex = 0;  // the farthest vertex strictly before the look-ahead point
    for (const auto& v : ahead) {
      if (v.along_m >= length - 1e-9) break;
      worst = std::max(worst, distanceToSegment(path[v.index], p, c, planar));
      last_vertex = v.along_m;
    }
    if (worst <= max_deviation_m || last_vertex <= 0) return c;
    // Shorten: a quarter of the way back towards the last vertex passed, and at least to it.
    length = std::max(last_vertex, length - std::max(0.1, 0.25 * (length - last_vertex)));
    if (length <= last_vertex + 1e-9) return pointAlong(path, at, last_vertex);  // the corner itself
  }
}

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
  out.target = chordLimitedLookahead(path_, p, at, params_.lookahead_m, params_.max_chord_deviation_m, true);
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
