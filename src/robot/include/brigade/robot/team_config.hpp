#pragma once
// The team file, <scenario>.team.yaml beside a scenario (or --team FILE): what the team was told
// about the field before the trial and how it plans to play it: the geodetic datum of the map
// frame, the shared take-off zone and, per robot, its onboard configuration, surveyed start pose,
// mission file, launch order and delay, sector, altitude band and landing zone. Robots and the
// station read it; the simulator does not (it has the scenario, which holds the truth).

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/angles.hpp"
#include "brigade/core/params.hpp"

namespace brigade::robot {

/// An axis-aligned box on the ground plane (x, y) [m].
struct GroundBox {
  std::vector<double> min{0.0, 0.0};  ///< (x, y)
  std::vector<double> max{0.0, 0.0};
  bool empty() const { return !(max[0] > min[0] && max[1] > min[1]); }
  bool contains(const Eigen::Vector2d& p) const { return p.x() >= min[0] && p.x() <= max[0] && p.y() >= min[1] && p.y() <= max[1]; }
  void visit(ParamVisitor& v);
};

struct TeamRobot {
  std::string name;
  std::string onboard;                                 ///< onboard file, relative to the team file
  Eigen::Vector3d start = Eigen::Vector3d::Zero();     ///< surveyed start position, map frame [m]
  double yaw = 0.0;                                    ///< surveyed start heading [rad]
  std::string mission;                                 ///< BT XML file, relative to the team file; empty: none
  int launch_order = 0;                                ///< the station starts missions by increasing order
  double launch_delay_s = 0.0;                         ///< after the previous robot's start (or the trial's)
  /// Where the robot may go when it cannot hear the team (stale team state); empty: anywhere.
  GroundBox sector;
  std::vector<double> altitude_band;                   ///< UAVs: [min, max] height [m]; empty: any
  std::vector<double> landing_zone;                    ///< [x, y, z]; empty: the start
  Pose3 startPose() const { return makePose(start.x(), start.y(), start.z(), 0, 0, yaw); }
  Eigen::Vector3d landingZone() const {
    return landing_zone.size() == 3 ? Eigen::Vector3d(landing_zone[0], landing_zone[1], landing_zone[2]) : start;
  }
  void visit(ParamVisitor& v);
};

struct TeamConfig {
  /// Latitude, longitude [deg] and altitude [m] of the map frame's origin (ENU). Required: the
  /// team surveys it; no default could be right.
  std::vector<double> datum;
  std::vector<TeamRobot> robots;
  GroundBox takeoff_zone;                ///< the shared take-off zone: one UAV in it at a time; empty: none
  double min_uav_separation_m = 3.0;     ///< the station holds a UAV that comes closer to another
  std::filesystem::path file;  ///< where it was read from (not a key)

  const TeamRobot* find(const std::string& name) const;
  std::filesystem::path onboardPath(const TeamRobot& r) const { return file.parent_path() / r.onboard; }
  std::filesystem::path missionPath(const TeamRobot& r) const { return file.parent_path() / r.mission; }
  /// The robots by launch order (ties: file order).
  std::vector<const TeamRobot*> launchSequence() const;
  void visit(ParamVisitor& v);
};

/// Reads and validates a team file (unique names, existing onboard and mission files, landing
/// zones at least 1.5 m apart).
TeamConfig loadTeamConfig(const std::filesystem::path& file);

/// The team file beside a scenario: a/b/default.yaml -> a/b/default.team.yaml.
std::filesystem::path teamFileFor(const std::filesystem::path& scenario);

}  // namespace brigade::robot
