#pragma once
// The UAV path tracker (the paper's): a saturated proportional controller per axis towards a
// carrot on the path, with a trapezoidal speed profile (acceleration-limited changes of the
// commanded velocity, slowing down to stop at the goal) and yaw alignment with the direction of
// travel or a requested heading. Commands are world-frame velocities for the DJI interface.
// It tracks the path, not the straight line to the goal: the carrot is pulled back along the
// path until the chord from the robot to it stays within `max_chord_deviation_m` of every vertex
// it passes (so a corner of an any-angle path, which hugs the inflated obstacles, is not cut), the
// saturation keeps the command's direction (scaling all axes by the tightest limit), and the
// speed ramps down before sharp turns as before the goal. The speed limits (a slow sweep, the ramp
// before a corner) bound the progress along the path only: the pull back onto it has the full
// axis limits, or a gust through the velocity loop pushes a slow UAV sideways into a facade.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/polyline.hpp"
#include "brigade/control/pure_pursuit.hpp"
#include "brigade/core/angles.hpp"
#include "brigade/core/params.hpp"
#include "brigade/msgs/navigation.hpp"

namespace brigade::control {

struct UavTrackerParams {
  double lookahead_m = 1.5;
  double gain_1_s = 1.0;             ///< proportional gain per axis [1/s]
  /// Gain back onto the path [1/s], outside the speed limit: gusts pass the velocity loop in part.
  double cross_track_gain_1_s = 1.2;
  /// The pull back also integrates the offset (map axes, kept across re-plans: it stands for the
  /// gust, not the path): the P pull alone let a 3-4 m/s gust (1 m/s of it through the velocity
  /// loop) hold an M600 1.2 m short of its attack point (trial1 seed 4, full mode) and push one
  /// 1.2 m off its path 2 m from the tower into its corner (default seed 12).
  double cross_track_integral_1_s = 0.5;   ///< integral over cross_track_gain_1_s [1/s]
  double cross_track_integral_max_m_s = 1.2;  ///< the most the integral asks for [m/s]
  double max_horizontal_m_s = 2.0;
  double max_vertical_m_s = 1.0;
  double max_acceleration_m_s2 = 1.5;
  /// Slowing down or turning away ramps at this instead (the autopilot's limit is 3 m/s^2):
  /// handed over at 2.6 m/s towards a wall 2.6 m off, the ramp-up's rate took 1.5 s to stop the
  /// M600's approach and it met the wall (trial1 seed 4).
  double max_braking_m_s2 = 3.0;
  double max_yaw_rate_rad_s = 0.8;
  double yaw_gain = 1.5;
  double goal_tolerance_m = 0.3;
  bool face_travel = true;  ///< turn the nose along the path (else hold the requested heading)
  double max_chord_deviation_m = 0.15;  ///< how far the straight line to the carrot may leave the path [m]
  double corner_speed_m_s = 0.5;        ///< speed through a right-angle turn (sharper: slower, gentler: faster)
  void visit(ParamVisitor& v) {
    v.value("lookahead_m", lookahead_m, "carrot distance along the path [m]", positive<double>());
    v.value("gain_1_s", gain_1_s, "proportional gain per axis [1/s]", positive<double>());
    v.value("cross_track_gain_1_s", cross_track_gain_1_s, "gain back onto the path, outside the speed limit [1/s]", positive<double>());
    v.value("cross_track_integral_1_s", cross_track_integral_1_s, "integral of the offset from the path over the gain back onto it [1/s]", {.min = 0.0, .max = 10.0});
    v.value("cross_track_integral_max_m_s", cross_track_integral_max_m_s, "the most the integral of the offset asks for [m/s]", {.min = 0.0, .max = 5.0});
    v.value("max_horizontal_m_s", max_horizontal_m_s, "horizontal speed limit per axis [m/s]", positive<double>());
    v.value("max_vertical_m_s", max_vertical_m_s, "vertical speed limit [m/s]", positive<double>());
    v.value("max_acceleration_m_s2", max_acceleration_m_s2, "trapezoidal profile acceleration [m/s^2]", positive<double>());
    v.value("max_braking_m_s2", max_braking_m_s2, "ramp of the command while slowing down or turning [m/s^2]", positive<double>());
    v.value("max_yaw_rate_rad_s", max_yaw_rate_rad_s, "yaw rate limit [rad/s]", positive<double>());
    v.value("yaw_gain", yaw_gain, "yaw rate per radian of heading error [1/s]", positive<double>());
    v.value("goal_tolerance_m", goal_tolerance_m, "distance at which the goal is reached [m]", positive<double>());
    v.value("face_travel", face_travel, "point the nose along the path");
    v.value("max_chord_deviation_m", max_chord_deviation_m, "how far the line to the carrot may leave the path at a corner [m]", {.min = 0.01, .max = 5.0});
    v.value("corner_speed_m_s", corner_speed_m_s, "speed through a right-angle turn [m/s]", positive<double>());
  }
};

class UavTracker {
 public:
  explicit UavTracker(UavTrackerParams params = {}) : params_(params) {}
  /// A new path in the world frame, and optionally the heading to reach at the goal, or with
  /// `hold_heading` to keep all along (a facade sweep keeps its camera on the wall).
  void setPath(std::vector<Eigen::Vector3d> path, std::optional<double> heading = std::nullopt, bool hold_heading = false);
  /// A lower horizontal speed limit for this path (a sweep slow enough for the thermal camera).
  void setSpeedLimit(std::optional<double> max_horizontal_m_s) { speed_limit_ = max_horizontal_m_s; }
  /// The world-frame velocity command for the current pose; `dt` is the time since the last call
  /// (for the acceleration limit).
  TrackerOutput compute(const Pose3& pose, double dt, Time stamp);
  const UavTrackerParams& params() const { return params_; }
  /// Forget the integral of the offset from the path (a new goal).
  void resetIntegral() { integral_.setZero(); }
  /// The carrot `lookahead_m` along the path from `at`, pulled back so that the chord from `p`
  /// passes every path vertex before it within `max_chord_deviation_m`.
  Eigen::Vector3d carrot(const Eigen::Vector3d& p, const PathPosition& at) const;
  /// The fastest speed from which the robot can still slow down (at max_acceleration_m_s2) to the
  /// corner speed of each sharp vertex ahead and to a stop at the goal.
  double profileSpeed(const PathPosition& at) const;

 private:
  UavTrackerParams params_;
  std::vector<Eigen::Vector3d> path_;
  std::optional<double> heading_;
  bool hold_heading_ = false;
  std::optional<double> speed_limit_;
  std::size_t progress_ = 0;
  Eigen::Vector3d last_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();  ///< of the offset from the path (map axes)
};

}  // namespace brigade::control
