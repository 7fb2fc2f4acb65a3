#include "brigade/robot/team_config.hpp"

#include <set>

namespace brigade::robot {

void TeamRobot::visit(ParamVisitor& v) {
  v.value("name", name, "the robot's name (its topics' prefix)");
  v.value("onboard", onboard, "its onboard configuration, relative to this file");
  v.value("start", start, "surveyed start position in the map frame [m]");
  v.value("yaw", yaw, "surveyed start heading [rad]", {.min = -2 * kPi, .max = 2 * kPi});
  v.check(!name.empty(), "name", "must not be empty");
  v.check(!onboard.empty(), "onboard", "must name the robot's onboard file");
}

void TeamConfig::visit(ParamVisitor& v) {
  v.values("datum", datum, "latitude [deg], longitude [deg], altitude [m] of the map origin (required)", {}, 3);
  v.list("robots", robots, "the team");
  v.check(datum.size() == 3, "datum", "is required: [latitude, longitude, altitude] of the map origin");
  v.check(datum.size() != 3 || (std::abs(datum[0]) <= 90 && std::abs(datum[1]) <= 180), "datum",
          "must be latitude within +-90 and longitude within +-180");
}

const TeamRobot* TeamConfig::find(const std::string& name) const {
  for (const auto& r : robots)
    if (r.name == name) return &r;
  return nullptr;
}

TeamConfig loadTeamConfig(const std::filesystem::path& file) {
  TeamConfig team = loadParams<TeamConfig>(file);
  team.file = file;
  std::set<std::string> names;
  for (const auto& r : team.robots) {
    if (!names.insert(r.name).second) failFile(file, "robot '{}' is listed twice", r.name);
    if (!std::filesystem::exists(team.onboardPath(r)))
      failFile(file, "robot '{}': onboard file {} does not exist", r.name, team.onboardPath(r).string());
  }
  if (team.robots.empty()) failFile(file, "robots: the team has no robot");
  return team;
}

std::filesystem::path teamFileFor(const std::filesystem::path& scenario) {
  auto p = scenario;
  p.replace_extension(".team.yaml");
  return p;
}

}  // namespace brigade::robot
