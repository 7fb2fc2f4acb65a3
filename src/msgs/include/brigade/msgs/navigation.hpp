#pragma once
// Poses, odometry, paths and the commands that move a robot.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "brigade/msgs/header.hpp"

namespace brigade::msgs {

/// How much a localizer trusts its pose: converged (one tight hypothesis that fits the map),
/// uncertain (spread out or a mediocre fit), lost (nothing fits: re-localizing).
enum class LocalizationHealth : std::uint8_t { Converged, Uncertain, Lost };

/// A pose in header.frame_id (geometry_msgs/PoseStamped with covariance of x y z roll pitch yaw).
struct Pose {
  Header header;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  /// Poses that do not come from a filter (a survey, ground truth) count as converged.
  LocalizationHealth health = LocalizationHealth::Converged;
};

/// Pose of child_frame_id in header.frame_id plus velocity in the child frame (nav_msgs/Odometry).
struct Odometry {
  Header header;
  std::string child_frame_id = "base_link";
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  /// False when the estimator could not constrain every degree of freedom (a corridor, an empty
  /// or degenerate scan): the pose is then a prediction, not a measurement; consumers should lean
  /// on other sensors.
  bool reliable = true;
};

struct Path {
  Header header;
  std::vector<Eigen::Isometry3d> poses;
};

/// The DJI-style velocity interface for UAVs and (vx, yaw rate) for the UGV.
struct VelocityCommand {
  Header header;  ///< frame_id "base_link" (body) or "map"/"odom" (world-aligned)
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();  ///< m/s
  double yaw_rate = 0;                               ///< rad/s
};

/// Target angles (or rates) of the UGV's pan & tilt unit.
struct PanTiltCommand {
  Header header;
  enum class Mode : std::uint8_t { Position, Velocity };
  Mode mode = Mode::Position;
  double pan = 0;   ///< rad or rad/s, positive to the left
  double tilt = 0;  ///< rad or rad/s, positive down
};

/// The autopilot's own manoeuvres (DJI SDK take-off and landing).
struct FlightModeCommand {
  Header header;
  enum class Action : std::uint8_t { TakeOff, Land };
  Action action = Action::TakeOff;
};

/// The autopilot's flight state, as DJI's SDK reports it (flight_status / display_mode): the
/// robot learns it is airborne from its autopilot, not from its own pose estimate.
struct FlightStatus {
  Header header;
  enum class Mode : std::uint8_t { OnGround, TakingOff, InAir, Landing };
  Mode mode = Mode::OnGround;
  bool airborne() const { return mode != Mode::OnGround; }
};

struct PumpCommand {
  Header header;
  bool on = false;
};

/// Electromagnet groups holding the fire blanket (rolling magnets first, then dropping magnets).
struct MagnetCommand {
  Header header;
  enum class Group : std::uint8_t { Rolling, Dropping, All };
  Group group = Group::All;
  bool energized = true;
};

/// What is left of a robot's extinguishing payload, as its pump controller and grippers know it.
struct PayloadState {
  Header header;
  double water_litres = 0;
  bool pump_on = false;
  int blankets_held = 0;
};

}  // namespace brigade::msgs
