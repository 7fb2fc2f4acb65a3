#pragma once
// Vehicle dynamics. UAVs take DJI-style velocity commands through a first-order lag with speed
// and acceleration limits, tilt to accelerate, and are pushed by wind gusts their velocity loop
// does not fully reject. The UGV is a skid-steer base that follows the floor under it.

#include <functional>

#include <Eigen/Core>

#include "brigade/core/angles.hpp"
#include "brigade/core/params.hpp"
#include "brigade/msgs/navigation.hpp"

namespace brigade::sim {

struct UavDynamicsParams {
  double max_horizontal_speed = 5.0;  ///< m/s
  double max_vertical_speed = 2.0;    ///< m/s
  double max_yaw_rate = 1.5;          ///< rad/s
  double time_constant_s = 0.4;       ///< velocity loop lag
  double max_acceleration = 3.0;      ///< m/s^2
  double takeoff_height = 1.2;        ///< DJI's automatic take-off climbs to this height [m]
  double takeoff_speed = 1.0;
  double landing_speed = 0.5;
  /// The automatic take-off and landing hold their place over the ground (a DJI's downward vision
  /// sensors): horizontal speed per metre of drift from where they began; 0: they drift with the
  /// gusts [1/s].
  double auto_hold_gain_1_s = 2.0;
  double gust_response = 0.3;  ///< fraction of the gust velocity the velocity loop lets through
  double radius_m = 0.6;       ///< collision sphere
  /// The attitude loop's lag: the tilt follows the acceleration it produces this much later (a
  /// multirotor does not tilt by 0.25 rad within one physics step).
  double attitude_time_constant_s = 0.15;
  void visit(ParamVisitor& v) {
    v.value("max_horizontal_speed", max_horizontal_speed, "horizontal speed limit [m/s]", positive<double>());
    v.value("max_vertical_speed", max_vertical_speed, "vertical speed limit [m/s]", positive<double>());
    v.value("max_yaw_rate", max_yaw_rate, "yaw rate limit [rad/s]", positive<double>());
    v.value("time_constant_s", time_constant_s, "first-order lag of the velocity loop [s]", positive<double>());
    v.value("max_acceleration", max_acceleration, "acceleration limit [m/s^2]", positive<double>());
    v.value("takeoff_height", takeoff_height, "height of the automatic take-off [m]", positive<double>());
    v.value("takeoff_speed", takeoff_speed, "climb speed of the automatic take-off [m/s]", positive<double>());
    v.value("landing_speed", landing_speed, "descent speed of the automatic landing [m/s]", positive<double>());
    v.value("auto_hold_gain_1_s", auto_hold_gain_1_s, "automatic take-off and landing: speed per metre of drift from where they began [1/s]", {.min = 0.0, .max = 10.0});
    v.value("gust_response", gust_response, "fraction of gusts not rejected", {.min = 0.0, .max = 1.0});
    v.value("radius_m", radius_m, "collision radius [m]", positive<double>());
    v.value("attitude_time_constant_s", attitude_time_constant_s, "lag of the tilt behind the acceleration [s]", {.min = 0.0, .max = 2.0});
  }
};

class UavDynamics {
 public:
  enum class Mode { Landed, TakingOff, Flying, Landing };
  UavDynamics(UavDynamicsParams params, const Eigen::Vector3d& position, double yaw);

  /// Velocity in the world frame ("map", "odom") or the yaw-aligned body frame ("base_link").
  /// Ignored unless flying.
  void command(const msgs::VelocityCommand& cmd);
  void takeOff();
  void land();
  /// Advances by dt seconds; `gust` is the wind's deviation from its mean, `ground_z` the height
  /// of whatever is below.
  void step(double dt, const Eigen::Vector3d& gust, double ground_z);

  Mode mode() const { return mode_; }
  Pose3 pose() const;
  const Eigen::Vector3d& position() const { return position_; }
  const Eigen::Vector3d& velocity() const { return velocity_; }
  const Eigen::Vector3d& acceleration() const { return acceleration_; }
  double yaw() const { return yaw_; }
  double yawRate() const { return yaw_rate_; }
  const UavDynamicsParams& params() const { return params_; }

 private:
  UavDynamicsParams params_;
  Mode mode_ = Mode::Landed;
  Eigen::Vector3d position_, velocity_ = Eigen::Vector3d::Zero(), acceleration_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d tilt_acceleration_ = Eigen::Vector3d::Zero();  ///< what the attitude shows (lagged)
  Eigen::Vector3d commanded_ = Eigen::Vector3d::Zero();
  double yaw_, yaw_rate_ = 0, commanded_yaw_rate_ = 0;
  double takeoff_target_z_ = 0;
  Eigen::Vector2d hold_at_ = Eigen::Vector2d::Zero();  ///< where the automatic take-off or landing began
};

struct UgvDynamicsParams {
  double max_speed = 0.7;        ///< SIAR's top speed [m/s]
  double max_yaw_rate = 1.0;     ///< rad/s
  double time_constant_s = 0.3;
  double max_acceleration = 1.0;
  double max_step_m = 0.15;      ///< highest floor step it climbs
  double radius_m = 0.55;
  void visit(ParamVisitor& v) {
    v.value("max_speed", max_speed, "speed limit [m/s]", positive<double>());
    v.value("max_yaw_rate", max_yaw_rate, "yaw rate limit [rad/s]", positive<double>());
    v.value("time_constant_s", time_constant_s, "first-order lag [s]", positive<double>());
    v.value("max_acceleration", max_acceleration, "acceleration limit [m/s^2]", positive<double>());
    v.value("max_step_m", max_step_m, "highest step it can climb [m]", {.min = 0.0});
    v.value("radius_m", radius_m, "collision radius [m]", positive<double>());
  }
};

class UgvDynamics {
 public:
  UgvDynamics(UgvDynamicsParams params, const Eigen::Vector3d& position, double yaw);
  /// linear.x is the forward speed, yaw_rate the turn rate; the rest is ignored.
  void command(const msgs::VelocityCommand& cmd);
  /// Advances by dt seconds; `floor_z_at(x, y)` gives the height of the floor it stands on there.
  void step(double dt, const std::function<double(double, double)>& floor_z_at);
  Pose3 pose() const { return makePose(position_.x(), position_.y(), position_.z(), 0, 0, yaw_); }
  const Eigen::Vector3d& position() const { return position_; }
  double speed() const { return speed_; }
  double yaw() const { return yaw_; }
  double yawRate() const { return yaw_rate_; }
  const UgvDynamicsParams& params() const { return params_; }

 private:
  UgvDynamicsParams params_;
  Eigen::Vector3d position_;
  double yaw_, speed_ = 0, yaw_rate_ = 0, commanded_speed_ = 0, commanded_yaw_rate_ = 0;
};

}  // namespace brigade::sim
