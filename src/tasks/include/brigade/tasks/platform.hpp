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
  /// UAVs: held apart from another UAV, by the station or yielding to it without the station
  /// (no progress then is not a stall; FlyThrough backs out of its window).
  bool held = false;
  /// The guard flies its own commands now (a hold it has begun), not the tasks': what their
  /// servos would integrate meanwhile is the hold's offset, not a gust's. A hold that waits
  /// (beside structure) is held but not overridden: the tasks' commands are flown.
  bool overridden = false;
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
