#pragma once
// tasks::Platform over the Bus, as on the real robot: the pose is the MCL's map-to-odom correction
// composed with the latest odometry (tf's map -> odom -> base_link), so the trackers get a pose at
// the odometry's rate although the filter updates only after enough motion; "airborne" is what the
// autopilot reports on <robot>/flight_status. Commands go to <robot>/cmd_vel and
// <robot>/flight_mode. An airborne UAV no task commands (a mission that failed half-way, a
// behaviour tree between nodes) holds its place, as PX4 falls back to Hold when offboard commands
// stop: the autopilot's own zero-velocity hover lets a gust carry it off (default.yaml seed 8's
// M210 drifted 30 s into the tower after its mission gave up).

#include <optional>
#include <string>
#include <vector>

#include "brigade/comm/bus.hpp"
#include "brigade/control/pi_servo.hpp"
#include "brigade/msgs/msgs.hpp"
#include "brigade/robot/map_pose_history.hpp"
#include "brigade/robot/separation_guard.hpp"
#include "brigade/tasks/platform.hpp"

namespace brigade::robot {

struct BusPlatformParams {
  double max_pose_age_s = 0.5;  ///< an older pose is not "localized" (a dead odometry)
  /// The velocity is the mean over this span of poses (two odometry periods: smooth enough for
  /// the servos' damping, and a tenth of a second late) [s].
  double velocity_span_s = 0.2;
  double idle_hold_after_s = 1.0;  ///< UAVs: no command for this long, airborne and not landing: hold the place
  /// The idle hold is a damped PI servo, as the guard's (a P pull of 1 1/s let gusts carry a
  /// UAV off by metres).
  double idle_hold_gain_1_s = 2.5;  ///< speed per metre off the held place [1/s]
  double idle_hold_integral_1_s = 0.5;  ///< integral over proportional gain [1/s]
  double idle_hold_damping = 1.0;   ///< speed taken off per m/s of drift
  double idle_hold_speed_m_s = 1.5;
};

class BusPlatform final : public tasks::Platform {
 public:
  BusPlatform(comm::Bus& bus, std::string robot, bool is_uav, BusPlatformParams params = {});
  bool isUav() const override { return is_uav_; }
  tasks::PlatformState state() const override;
  void sendVelocity(const msgs::VelocityCommand& command) override;
  void sendFlightMode(msgs::FlightModeCommand::Action action) override;

  /// The localizer's last health (Lost before its first pose).
  msgs::LocalizationHealth health() const { return poses_.health(); }
  const MapPoseHistory& poses() const { return poses_; }
  bool hasFlightStatus() const { return flight_.has_value(); }
  const std::string& robot() const { return robot_; }
  /// UAVs: every velocity command passes the guard (held by the station, or kept in the sector).
  void setGuard(const SeparationGuard* guard) { guard_ = guard; }

 private:
  comm::Bus* bus_;
  std::string robot_;
  bool is_uav_;
  BusPlatformParams params_;
  MapPoseHistory poses_;
  std::optional<msgs::FlightStatus> flight_;
  std::optional<Eigen::Vector3d> wind_;  ///< from the team state the station relays
  const SeparationGuard* guard_ = nullptr;
  void idleHold();
  void publish(const msgs::VelocityCommand& command);
  Time last_command_{};
  bool landing_ = false;  ///< a Land was sent and the autopilot still reports airborne
  std::optional<Eigen::Vector3d> idle_at_;  ///< where the idle hold keeps the UAV
  control::PiServo idle_servo_;
  Time idle_step_;
  std::vector<comm::Subscription> subscriptions_;
};

}  // namespace brigade::robot
