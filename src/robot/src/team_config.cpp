#include "brigade/robot/team_config.hpp"

#include <algorithm>
#include <set>

namespace brigade::robot {

void GroundBox::visit(ParamVisitor& v) {
  v.values("min", min, "minimum corner (x, y) [m]", {}, 2);
  v.values("max", max, "maximum corner (x, y) [m]", {}, 2);
  v.check(min == max || (max[0] > min[0] && max[1] > min[1]), "max", "must be above min in x and y");
}

void TeamRobot::visit(ParamVisitor& v) {
  v.value("name", name, "the robot's name (its topics' prefix)");
  v.value("onboard", onboard, "its onboard configuration, relative to this file");
  v.value("start", start, "surveyed start position in the map frame [m]");
  v.value("yaw", yaw, "surveyed start heading [rad]", {.min = -2 * kPi, .max = 2 * kPi});
  v.value("mission", mission, "its mission (BehaviorTree.CPP v4 XML), relative to this file");
  v.value("launch_order", launch_order, "the station starts missions by increasing order", {.min = 0, .max = 100});
  v.value("launch_delay_s", launch_delay_s, "wait after the previous launch [s]", {.min = 0.0, .max = 1800.0});
  v.group("sector", sector, "where it stays when the team state is stale");
  v.values("altitude_band", altitude_band, "UAVs: [min, max] flight height [m] when the team state is stale", {.min = 0.0});
  v.values("landing_zone", landing_zone, "its landing zone [x, y, z] (default: the start)");
  v.check(!name.empty(), "name", "must not be empty");
  v.check(!onboard.empty(), "onboard", "must name the robot's onboard file");
  v.check(altitude_band.empty() || (altitude_band.size() == 2 && altitude_band[1] > altitude_band[0]), "altitude_band",
          "must be [min, max] with max > min");
  v.check(landing_zone.empty() || landing_zone.size() == 3, "landing_zone", "must be [x, y, z]");
}

void TeamConfig::visit(ParamVisitor& v) {
  v.values("datum", datum, "latitude [deg], longitude [deg], altitude [m] of the map origin (required)", {}, 3);
  v.list("robots", robots, "the team");
  v.group("takeoff_zone", takeoff_zone, "the shared take-off zone (one UAV taking off at a time)");
  v.value("min_uav_separation_m", min_uav_separation_m, "minimum distance kept between airborne UAVs [m]", {.min = 0.5, .max = 50.0});
  v.check(datum.size() == 3, "datum", "is required: [latitude, longitude, altitude] of the map origin");
  v.check(datum.size() != 3 || (std::abs(datum[0]) <= 90 && std::abs(datum[1]) <= 180), "datum",
          "must be latitude within +-90 and longitude within +-180");
}

std::vector<const TeamRobot*> TeamConfig::launchSequence() const {
  std::vector<const TeamRobot*> out;
  for (const auto& r : robots) out.push_back(&r);
  std::stable_sort(out.begin(), out.end(), [](const TeamRobot* a, const TeamRobot* b) { return a->launch_order < b->launch_order; });
  return out;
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
    if (!r.mission.empty() && !std::filesystem::exists(team.missionPath(r)))
      failFile(file, "robot '{}': mission file {} does not exist", r.name, team.missionPath(r).string());
  }
  for (std::size_t i = 0; i < team.robots.size(); ++i)
    for (std::size_t j = i + 1; j < team.robots.size(); ++j) {
      const auto& a = team.robots[i];
      const auto& b = team.robots[j];
      if ((a.landingZone() - b.landingZone()).head<2>().norm() < 1.5)
        failFile(file, "robots '{}' and '{}' share a landing zone (closer than 1.5 m)", a.name, b.name);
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
