#pragma once
// The mapping run of `brigade map build`, callable by the trial (which maps first when its cache
// has no prior map for the arena).

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "brigade/sim/mapping_pilot.hpp"

namespace brigade::app {

struct MapBuildRequest {
  std::filesystem::path scenario;
  std::filesystem::path team;  ///< empty: <scenario>.team.yaml
  std::filesystem::path out;
  std::optional<std::uint64_t> seed;
  sim::MappingFlightParams flight;
  double max_seconds = 1200;
  bool live = false;  ///< a progress line on the terminal
};

/// Runs the mapping flight and writes map.bt, map.pcd, the trajectories and calibration.yaml to
/// `out`; returns the figures (`brigade map build --json`). Throws brigade::Error.
nlohmann::json buildPriorMap(const MapBuildRequest& request);

}  // namespace brigade::app
