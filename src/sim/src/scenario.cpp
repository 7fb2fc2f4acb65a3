#include "brigade/sim/scenario.hpp"

#include <algorithm>
#include <set>

#include <yaml-cpp/yaml.h>

namespace brigade::sim {

namespace {

int lineOf(const YAML::Node& list, std::size_t i) {
  return list && list.IsSequence() && i < list.size() ? list[i].Mark().line + 1 : 0;
}

std::uint32_t materialIndex(const World& w, const std::string& name) {
  for (std::size_t i = 0; i < w.materials.size(); ++i)
    if (w.materials[i].name == name) return static_cast<std::uint32_t>(i);
  return static_cast<std::uint32_t>(w.materials.size());
}

bool boxesOverlap(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& b0, const Eigen::Vector3d& b1) {
  return (a0.array() < b1.array()).all() && (b0.array() < a1.array()).all();
}

void addClutterBox(World& w, const BoxSpec& b, const std::filesystem::path& file, int line, const std::string& key) {
  const auto m = materialIndex(w, b.material);
  if (m == w.materials.size()) throw ParamError(file, line, key + ".material", "unknown arena material '" + b.material + "'");
  if ((b.min.array() < w.bounds_min.array()).any() || (b.max.array() > w.bounds_max.array()).any())
    throw ParamError(file, line, key, "clutter box '" + b.name + "' reaches outside the arena");
  w.addSolidBox(b.min, b.max, w.addSurface({b.name, m, false}));
}

}  // namespace

Scenario loadScenario(const std::filesystem::path& file, std::optional<std::uint64_t> seed, ScenarioLoadOptions options) {
  Scenario s;
  s.file = file;
  const YAML::Node root = parseYamlFile(file);
  s.spec = readParams<ScenarioSpec>(root, file);
  if (seed) s.spec.seed = *seed;
  const auto dir = file.parent_path();
  const auto arena_file = dir / s.spec.arena;
  const ArenaSpec arena = loadArenaSpec(arena_file);
  s.world = buildWorld(arena, arena_file);
  const RandomStream trial(s.spec.seed);

  for (std::size_t i = 0; options.clutter && i < s.spec.clutter.size(); ++i)
    addClutterBox(s.world, s.spec.clutter[i], file, lineOf(root["clutter"], i), "clutter[" + std::to_string(i) + "]");

  // Fires: every candidate site of the arena must be valid, so that any draw is.
  const YAML::Node arena_root = parseYamlFile(arena_file);
  for (std::size_t i = 0; i < arena.fire_sites.size(); ++i) {
    const std::string problem = fireProblem(s.world, makeFire(arena.fire_sites[i], s.spec.fire_targets));
    if (!problem.empty())
      throw ParamError(arena_file, lineOf(arena_root["fire_sites"], i), "fire_sites[" + std::to_string(i) + "].position", problem);
  }
  const int outdoor_count = s.spec.variant == "grand_challenge" ? 0 : 2;
  std::vector<FireSpec> fires;
  if (s.spec.fire_placement == "fixed") {
    fires = s.spec.fires;
  } else {
    try {
      fires = drawFires(arena.fire_sites, outdoor_count, trial.child("fires"));
    } catch (const Error& e) {
      throw ParamError(arena_file, 0, "fire_sites", e.what());
    }
  }
  std::set<std::string> fire_names;
  for (std::size_t i = 0; i < fires.size(); ++i) {
    Fire f = makeFire(fires[i], s.spec.fire_targets);
    const int line = lineOf(root["fires"], i);
    const std::string key = "fires[" + std::to_string(i) + "]";
    if (!fire_names.insert(f.name).second) throw ParamError(file, line, key + ".name", "fire '" + f.name + "' appears twice");
    const std::string problem = fireProblem(s.world, f);
    if (!problem.empty()) throw ParamError(file, line, key + ".position", problem);
    if (s.spec.variant == "grand_challenge" && f.kind == msgs::FireKind::Outdoor)
      throw ParamError(file, line, key + ".kind", "the grand challenge has no outdoor (blanket) fires");
    s.fires.push_back(f);
  }

  std::set<std::string> names;
  const YAML::Node robots = root["robots"];
  for (std::size_t i = 0; i < s.spec.robots.size(); ++i) {
    auto& r = s.spec.robots[i];
    const int line = lineOf(robots, i);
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
    if (r.loaded.kind == "uav" && !s.spec.takeoff_zone.empty() && !s.spec.takeoff_zone.contains(r.start))
      throw ParamError(file, line, key + ".start", "UAV '" + r.name + "' must start in the shared take-off zone");
    if (r.landing_zone.empty()) r.landing_zone = {r.start.x(), r.start.y(), r.start.z()};
  }
  for (std::size_t i = 0; i < s.spec.resets.size(); ++i)
    if (!names.count(s.spec.resets[i].robot))
      throw ParamError(file, lineOf(root["resets"], i), "resets[" + std::to_string(i) + "].robot",
                       "no robot named '" + s.spec.resets[i].robot + "'");

  // Hot things that are not fires: inside the arena, a name each.
  std::set<std::string> hot_names;
  for (std::size_t i = 0; i < s.spec.hot_objects.size(); ++i) {
    auto& h = s.spec.hot_objects[i];
    const int line = lineOf(root["hot_objects"], i);
    const std::string key = "hot_objects[" + std::to_string(i) + "]";
    if (h.name.empty()) h.name = fmt::format("{}_{}", h.kind, i);
    if (!hot_names.insert(h.name).second) throw ParamError(file, line, key + ".name", "hot object '" + h.name + "' appears twice");
    const auto outside = [&](const Eigen::Vector3d& p) {
      return (p.array() < s.world.bounds_min.array()).any() || (p.array() > s.world.bounds_max.array()).any();
    };
    if (outside(h.position)) throw ParamError(file, line, key + ".position", "hot object '" + h.name + "' lies outside the arena");
    if (h.kind == "exhaust" && h.speed_m_s > 0 && outside(h.path_to))
      throw ParamError(file, line, key + ".path_to", "the path of '" + h.name + "' leaves the arena");
    s.hot_objects.emplace_back(h, s.world.ambient_celsius);
  }
  // Comm outages name hosts of the team (or the station); mounting errors name robots and cameras.
  const auto known_host = [&](const std::string& h) { return h == "station" || names.count(h) > 0; };
  for (std::size_t i = 0; i < s.spec.comm_outages.size(); ++i) {
    const auto& c = s.spec.comm_outages[i];
    const int line = lineOf(root["comm_outages"], i);
    const std::string key = "comm_outages[" + std::to_string(i) + "]";
    if (!known_host(c.host)) throw ParamError(file, line, key + ".host", "no robot named '" + c.host + "' (nor the station)");
    if (!c.peer.empty() && !known_host(c.peer)) throw ParamError(file, line, key + ".peer", "no robot named '" + c.peer + "' (nor the station)");
    if (c.peer == c.host) throw ParamError(file, line, key + ".peer", "a host has no link to itself");
  }
  std::set<std::string> misaligned;
  for (std::size_t i = 0; i < s.spec.mounting_errors.size(); ++i) {
    const auto& m = s.spec.mounting_errors[i];
    const int line = lineOf(root["mounting_errors"], i);
    const std::string key = "mounting_errors[" + std::to_string(i) + "]";
    const auto robot = std::find_if(s.spec.robots.begin(), s.spec.robots.end(), [&](const RobotSpec& r) { return r.name == m.robot; });
    if (robot == s.spec.robots.end()) throw ParamError(file, line, key + ".robot", "no robot named '" + m.robot + "'");
    if (!misaligned.insert(m.robot).second) throw ParamError(file, line, key + ".robot", "robot '" + m.robot + "' has two entries");
    const auto& n = m.nozzle;
    const bool nozzle_error = n.pan_deg != 0 || n.tilt_deg != 0 || n.roll_deg != 0 || n.offset.norm() > 0;
    if (nozzle_error && !robot->loaded.has_pump) throw ParamError(file, line, key + ".nozzle", "robot '" + m.robot + "' has no nozzle");
    for (std::size_t c = 0; c < m.cameras.size(); ++c) {
      const auto& cams = robot->loaded.thermal_cameras;
      if (std::none_of(cams.begin(), cams.end(), [&](const ThermalCameraParams& p) { return p.name == m.cameras[c].camera; }))
        throw ParamError(file, line, key + ".cameras[" + std::to_string(c) + "].camera",
                         "robot '" + m.robot + "' has no camera named '" + m.cameras[c].camera + "'");
    }
  }

  // Random clutter last: it keeps clear of robots, fires, the take-off zone and other geometry.
  const auto& rc = s.spec.random_clutter;
  const int rc_line = root["random_clutter"] ? root["random_clutter"].Mark().line + 1 : 0;
  if (rc.count > 0 && materialIndex(s.world, rc.material) == s.world.materials.size())
    throw ParamError(file, rc_line, "random_clutter.material",
                     "unknown arena material '" + rc.material + "'");
  auto rng = trial.child("clutter").at(0);
  int placed = 0;
  const int wanted = options.clutter ? rc.count : 0;
  for (int attempt = 0; placed < wanted && attempt < 1000 * wanted; ++attempt) {
    const double sx = rc.min_size_m + (rc.max_size_m - rc.min_size_m) * rng.uniform();
    const double sy = rc.min_size_m + (rc.max_size_m - rc.min_size_m) * rng.uniform();
    const double sz = 0.4 + (rc.max_height_m - 0.4) * rng.uniform();
    const Eigen::Vector3d c(rc.region_min.x() + (rc.region_max.x() - rc.region_min.x()) * rng.uniform(),
                            rc.region_min.y() + (rc.region_max.y() - rc.region_min.y()) * rng.uniform(), s.world.ground_z);
    const Eigen::Vector3d lo(c.x() - sx / 2, c.y() - sy / 2, s.world.ground_z), hi(c.x() + sx / 2, c.y() + sy / 2, s.world.ground_z + sz);
    const Eigen::Vector3d clear(rc.keep_clear_m, rc.keep_clear_m, 0.0);
    const Eigen::Vector3d overhead(rc.keep_clear_m, rc.keep_clear_m, 100.0);  // nothing under roofs or slabs
    bool ok = (lo.array() > s.world.bounds_min.array()).all() && (hi.array() < s.world.bounds_max.array()).all();
    for (const auto& solid : s.world.solids)
      ok = ok && (solid.max.z() <= s.world.ground_z + 1e-9 || !boxesOverlap(lo - clear, hi + overhead, solid.min, solid.max));
    for (const auto& f : s.fires) ok = ok && !boxesOverlap(lo - clear, hi + clear, f.position - Eigen::Vector3d(0, 0, 1), f.position + Eigen::Vector3d(0, 0, 1));
    for (const auto& r : s.spec.robots) ok = ok && !boxesOverlap(lo - clear, hi + clear, r.start, r.start + Eigen::Vector3d(0, 0, 1));
    if (!s.spec.takeoff_zone.empty())
      ok = ok && !boxesOverlap(lo - clear, hi + clear, s.spec.takeoff_zone.min, s.spec.takeoff_zone.max + Eigen::Vector3d(0, 0, 1));
    if (!ok) continue;
    BoxSpec b;
    b.name = fmt::format("clutter_{}", placed++);
    b.min = lo;
    b.max = hi;
    b.material = rc.material;
    addClutterBox(s.world, b, file, 0, "random_clutter");
  }
  if (placed < wanted)
    throw ParamError(file, rc_line, "random_clutter.count",
                     fmt::format("only {} of {} clutter boxes fit in the region with the clearance asked", placed, rc.count));
  return s;
}

}  // namespace brigade::sim
