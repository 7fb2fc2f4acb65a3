#pragma once
// What the motion tasks need from a robot: its localized state and its command outputs. The
// robot module implements it over the Bus (localization in, R/cmd_vel and R/flight_mode out).

#include <optional>

#include <Eigen/Geometry>

#include "brigade/core/time.hpp"
#include "brigade/msgs/navigation.hpp"

namespace brigade::tasks {

struct PlatformState {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< localized, map frame
  Time stamp;
  bool localized = false;  ///< a pose estimate is available and recent
  /// Map frame, from the poses of the last fraction of a second [m/s]; nothing without them.
  std::optional<Eigen::Vector3d> velocity;
  bool airborne = false;   ///< UAVs: flying (off the ground, autopilot in the air)
  /// The mean wind the station's anemometer measured, map axes [m/s]; nothing without one.
  std::optional<Eigen::Vector3d> wind;
  /// UAVs: the station holds it apart from another UAV (its commands are overridden meanwhile:
  /// no progress then is not a stall).
  bool held = false;
};

class Platform {
 public:
  virtual ~Platform() = default;
  virtual bool isUav() const = 0;
  virtual PlatformState state() const = 0;
  virtual void sendVelocity(const msgs::VelocityCommand& command) = 0;
  /// UAVs: the autopilot's own take-off and landing.
  virtual void sendFlightMode(msgs::FlightModeCommand::Action action) = 0;
};

}  // namespace brigade::tasks
