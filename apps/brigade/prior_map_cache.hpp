#pragma once
// The trial's prior-map cache: the mapping run's output (map.bt, calibration.yaml, ...) under the
// build folder, in a directory named by a hash of everything the map depends on (the arena, the
// robots that map with their profiles (less the thermal cameras, which the mapping run takes off)
// and the odometry and mounting sections of their onboard files, the mapping flight's parameters, the program version),
// so a stale map is never used. A missing map is built by the mapping run first.

#include <filesystem>
#include <string>

#include "brigade/robot/team_config.hpp"
#include "brigade/sim/mapping_pilot.hpp"
#include "brigade/sim/scenario.hpp"

namespace brigade::app {

/// The cache key (16 hex digits) for mapping `scenario` with `team` and `flight`.
std::string priorMapKey(const sim::Scenario& scenario, const robot::TeamConfig& team, const sim::MappingFlightParams& flight);

struct PriorMapCacheRequest {
  std::filesystem::path scenario;
  std::filesystem::path team;
  std::filesystem::path cache_dir;  ///< e.g. <build>/cache
  sim::MappingFlightParams flight;
  double max_seconds = 1200;
  bool live = false;
};

/// The folder holding the prior map for the request, mapping first when the cache has none
/// (written to a temporary folder and renamed: never half a map). `built` says whether it mapped.
std::filesystem::path ensurePriorMap(const PriorMapCacheRequest& request, bool& built);

}  // namespace brigade::app
