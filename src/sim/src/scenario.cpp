#include "brigade/sim/scenario.hpp"

#include <set>

#include <yaml-cpp/yaml.h>

namespace brigade::sim {

Scenario loadScenario(const std::filesystem::path& file) {
  Scenario s;
  s.file = file;
  const YAML::Node root = parseYamlFile(file);
  s.spec = readParams<ScenarioSpec>(root, file);
  const auto dir = file.parent_path();
  const auto arena_file = dir / s.spec.arena;
  s.world = buildWorld(loadArenaSpec(arena_file), arena_file);
  std::set<std::string> names;
  const YAML::Node robots = root["robots"];
  for (std::size_t i = 0; i < s.spec.robots.size(); ++i) {
    auto& r = s.spec.robots[i];
    const int line = robots && robots[i] ? robots[i].Mark().line + 1 : 0;
    const std::string key = "robots[" + std::to_string(i) + "]";
    if (r.name.empty()) throw ParamError(file, line, key + ".name", "every robot needs a name");
    if (!names.insert(r.name).second) throw ParamError(file, line, key + ".name", "robot '" + r.name + "' appears twice");
    if (r.profile.empty()) throw ParamError(file, line, key + ".profile", "every robot needs a profile file");
    r.loaded = loadParams<RobotProfile>(dir / r.profile);
    const double radius = r.loaded.kind == "uav" ? r.loaded.uav.radius_m : r.loaded.ugv.radius_m;
    const Eigen::Vector3d centre = r.start + Eigen::Vector3d(0, 0, radius);
    if (s.world.insideSolid(centre, 0.9 * radius)) {
      throw ParamError(file, line, key + ".start",
                       fmt::format("robot '{}' would start inside the geometry at ({}, {}, {})", r.name, r.start.x(), r.start.y(), r.start.z()));
    }
    if ((r.start.array() < s.world.bounds_min.array()).any() || (r.start.array() > s.world.bounds_max.array()).any()) {
      throw ParamError(file, line, key + ".start", "robot '" + r.name + "' would start outside the arena");
    }
  }
  return s;
}

}  // namespace brigade::sim
