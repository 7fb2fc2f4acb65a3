#include "prior_map_cache.hpp"

#include <unistd.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "brigade/core/error.hpp"
#include "brigade/core/params.hpp"
#include "brigade/robot/onboard_config.hpp"
#include "map_build.hpp"

namespace brigade::app {

namespace {
struct Fnv {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void add(const std::string& s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 0x100000001b3ull;
    }
    add8(s.size());
  }
  void add8(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      h ^= (v >> (8 * i)) & 0xff;
      h *= 0x100000001b3ull;
    }
  }
};
std::string fileBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw FileError(p, "cannot read it");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// What of a robot's onboard file the mapping run reads: its sensors' mounting and LOAM. The
// fire, navigation and localization sections can change without invalidating the map.
struct MappingInputs {
  robot::OnboardConfig c;
  void visit(ParamVisitor& v) {
    v.group("lidar", c.lidar, "");
    v.group("imu", c.imu, "");
    v.value("odometry_source", c.odometry_source, "");
    v.group("odometry", c.odometry, "");
    v.value("odometry_uses_gyro", c.odometry_uses_gyro, "");
    v.group("odometry_compute", c.odometry_compute, "");
  }
};
// The robot's simulated hardware as the mapping run has it: without its thermal cameras (the run
// takes them off), so a camera's mounting can change without a new map.
std::string mappingProfile(const sim::RobotProfile& profile) {
  sim::RobotProfile copy = profile;
  copy.thermal_cameras.clear();
  YamlParamWriter w;
  copy.visit(w);
  return w.str();
}
std::string mappingInputs(const std::filesystem::path& onboard_file) {
  MappingInputs in{robot::loadOnboardConfig(onboard_file)};
  YamlParamWriter w;
  in.visit(w);
  return w.str();
}
}  // namespace

std::string priorMapKey(const sim::Scenario& scenario, const robot::TeamConfig& team, const sim::MappingFlightParams& flight) {
  Fnv f;
  f.add(BRIGADE_VERSION);
  const auto dir = scenario.file.parent_path();
  f.add(fileBytes(dir / scenario.spec.arena));
  f.add(fmt::format("{:.9g},{:.9g},{:.9g}", scenario.spec.geo_origin[0], scenario.spec.geo_origin[1], scenario.spec.geo_origin[2]));
  for (const auto& r : scenario.spec.robots) {
    f.add(r.name);
    f.add(mappingProfile(r.loaded));
    f.add(fmt::format("{:.6f},{:.6f},{:.6f},{:.6f}", r.start.x(), r.start.y(), r.start.z(), r.yaw));
    if (const auto* t = team.find(r.name)) f.add(mappingInputs(team.onboardPath(*t)));
  }
  f.add(fmt::format("{}", fmt::join(team.datum, ",")));
  YamlParamWriter w;
  sim::MappingFlightParams copy = flight;
  copy.visit(w);
  f.add(w.str());
  return fmt::format("{:016x}", f.h);
}

std::filesystem::path ensurePriorMap(const PriorMapCacheRequest& request, bool& built) {
  built = false;
  const sim::Scenario scenario = sim::loadScenario(request.scenario, std::nullopt, {.clutter = false});
  const robot::TeamConfig team = robot::loadTeamConfig(request.team);
  const std::string key = priorMapKey(scenario, team, request.flight);
  const std::filesystem::path dir = request.cache_dir / "prior_maps" / fmt::format("{}-{}", scenario.spec.name, key);
  if (std::filesystem::exists(dir / "map.bt") && std::filesystem::exists(dir / "calibration.yaml")) return dir;
  std::filesystem::create_directories(dir.parent_path());
  const std::filesystem::path tmp = dir.string() + fmt::format(".tmp-{}", ::getpid());
  std::filesystem::remove_all(tmp);
  if (request.live) std::cout << fmt::format("no prior map of {} in the cache: mapping first (brigade map build)\n", scenario.spec.name) << std::flush;
  MapBuildRequest m;
  m.scenario = request.scenario;
  m.team = request.team;
  m.out = tmp;
  m.flight = request.flight;
  m.max_seconds = request.max_seconds;
  m.live = request.live;
  try {
    buildPriorMap(m);
  } catch (...) {
    std::filesystem::remove_all(tmp);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, dir, ec);
  if (ec) {  // another run finished the same map first: keep theirs
    std::filesystem::remove_all(tmp);
    if (!std::filesystem::exists(dir / "map.bt")) throw FileError(dir, "cannot store the prior map: " + ec.message());
  }
  built = true;
  return dir;
}

}  // namespace brigade::app
