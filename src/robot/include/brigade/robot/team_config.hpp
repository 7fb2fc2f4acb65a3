#pragma once
// The team file, <scenario>.team.yaml beside a scenario (or --team FILE): what the team was told
// about the field before the trial: the geodetic datum of the map frame and, per robot, its
// onboard configuration and surveyed start pose. Robots and the station read it; the simulator
// does not (it has the scenario, which holds the truth).

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/angles.hpp"
#include "brigade/core/params.hpp"

namespace brigade::robot {

struct TeamRobot {
  std::string name;
  std::string onboard;                                 ///< onboard file, relative to the team file
  Eigen::Vector3d start = Eigen::Vector3d::Zero();     ///< surveyed start position, map frame [m]
  double yaw = 0.0;                                    ///< surveyed start heading [rad]
  Pose3 startPose() const { return makePose(start.x(), start.y(), start.z(), 0, 0, yaw); }
  void visit(ParamVisitor& v);
};

struct TeamConfig {
  /// Latitude, longitude [deg] and altitude [m] of the map frame's origin (ENU). Required: the
  /// team surveys it; no default could be right.
  std::vector<double> datum;
  std::vector<TeamRobot> robots;
  std::filesystem::path file;  ///< where it was read from (not a key)

  const TeamRobot* find(const std::string& name) const;
  std::filesystem::path onboardPath(const TeamRobot& r) const { return file.parent_path() / r.onboard; }
  void visit(ParamVisitor& v);
};

/// Reads and validates a team file (unique names, existing onboard files).
TeamConfig loadTeamConfig(const std::filesystem::path& file);

/// The team file beside a scenario: a/b/default.yaml -> a/b/default.team.yaml.
std::filesystem::path teamFileFor(const std::filesystem::path& scenario);

}  // namespace brigade::robot
