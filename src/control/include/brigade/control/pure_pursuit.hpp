#pragma once
// Pure pursuit for the skid-steer UGV (the paper's tracker): steer towards the point one
// look-ahead distance along the path, with the heading change atan2(y, x) of that point in the
// robot frame; slow down near the goal and in sharp turns, turn in place when the point is far off
// to the side, stop within the goal tolerance. The look-ahead point is pulled back along the path
// until the chord to it passes each path vertex before it within `max_chord_deviation_m`, as the
// UAV tracker's carrot: a look-ahead past a turn just beyond a door cut the corner into its jamb.

#include <vector>

#include <Eigen/Core>

#include "brigade/core/polyline.hpp"
#include "brigade/core/angles.hpp"
#include "brigade/core/params.hpp"
#include "brigade/msgs/navigation.hpp"

namespace brigade::control {

struct PurePursuitParams {
  double lookahead_m = 0.8;
  double max_speed_m_s = 0.7;       ///< SIAR's top speed
  double max_yaw_rate_rad_s = 1.0;
  double heading_gain = 1.5;        ///< yaw rate per radian of heading change
  double rotate_in_place_rad = 0.8; ///< beyond this heading change, turn without driving
  double slow_down_radius_m = 1.0;  ///< speed falls linearly to the goal within this distance
  double min_speed_m_s = 0.05;
  double goal_tolerance_m = 0.2;
  double max_chord_deviation_m = 0.1;  ///< how far the line to the look-ahead point may leave the path [m]
  void visit(ParamVisitor& v) {
    v.value("lookahead_m", lookahead_m, "look-ahead distance [m]", positive<double>());
    v.value("max_speed_m_s", max_speed_m_s, "speed limit [m/s]", positive<double>());
    v.value("max_yaw_rate_rad_s", max_yaw_rate_rad_s, "yaw rate limit [rad/s]", positive<double>());
    v.value("heading_gain", heading_gain, "yaw rate per radian of heading change [1/s]", positive<double>());
    v.value("rotate_in_place_rad", rotate_in_place_rad, "heading change beyond which it turns in place [rad]", {.min = 0.0, .max = 3.2});
    v.value("slow_down_radius_m", slow_down_radius_m, "slow-down distance before the goal [m]", {.min = 0.0});
    v.value("min_speed_m_s", min_speed_m_s, "slowest forward speed while tracking [m/s]", {.min = 0.0});
    v.value("goal_tolerance_m", goal_tolerance_m, "distance at which the goal is reached [m]", positive<double>());
    v.value("max_chord_deviation_m", max_chord_deviation_m, "how far the line to the look-ahead point may leave the path at a turn [m]", {.min = 0.01, .max = 5.0});
  }
};

/// The point `lookahead_m` along `path` from `at`, pulled back until the chord from `p` to it
/// passes every path vertex before it within `max_deviation_m` (at least to the last vertex
/// passed: a corner itself). `planar` measures in x-y only.
Eigen::Vector3d chordLimitedLookahead(const std::vector<Eigen::Vector3d>& path, const Eigen::Vector3d& p, const PathPosition& at, double lookahead_m,
                                      double max_deviation_m, bool planar = false);

enum class TrackingStatus { Tracking, GoalReached, NoPath };

struct TrackerOutput {
  msgs::VelocityCommand command;
  TrackingStatus status = TrackingStatus::NoPath;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< the look-ahead point
  double cross_track_m = 0.0;
};

class PurePursuit {
 public:
  explicit PurePursuit(PurePursuitParams params = {}) : params_(params) {}
  /// A new path (in the world frame); tracking starts from its beginning.
  void setPath(std::vector<Eigen::Vector3d> path);
  /// The command (base_link: vx and yaw rate) for the robot's pose in the world.
  TrackerOutput compute(const Pose3& pose, Time stamp);
  const PurePursuitParams& params() const { return params_; }

 private:
  PurePursuitParams params_;
  std::vector<Eigen::Vector3d> path_;
  std::size_t progress_ = 0;
};

}  // namespace brigade::control
