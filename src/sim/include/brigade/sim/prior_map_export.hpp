#pragma once
// `brigade map truth`: the prior map and calibration a perfect mapping flight would produce,
// straight from the simulator's ground truth, in the layout of `brigade map build` (DIR/map.bt,
// DIR/calibration.yaml). A stand-in for the LOAM mapping flight, and for the trial's --fast mode.

#include <filesystem>

#include "brigade/map/prior_map_calibration.hpp"
#include "brigade/map/voxel_grid.hpp"
#include "brigade/sim/scenario.hpp"

namespace brigade::sim {

/// The surfaces marked `in_prior_map` (not the per-trial clutter) voxelised at `resolution`,
/// cells aligned to multiples of it as OctoMap's keys are. A surface on a cell boundary fills the
/// cells on both sides (the ground at z = 0: [-res, res)), as a mapping flight's noisy points do,
/// so that surfaces stay centred. Free: every other cell in the world's bounds that is not inside
/// a mapped solid; the insides of walls stay unknown.
map::VoxelGrid priorMapGrid(const World& world, double resolution = 0.2);

/// The known answers: the GPS frame (the team file's datum, `<scenario>.team.yaml` beside the
/// scenario, against the scenario's geo origin; identity without a team file), the GPS noise,
/// the compass offset (minus the IMU's bias) and the compass residual (its spatial distortion
/// and noise), from the first UAV's profile (the first robot's without UAVs).
map::PriorMapCalibration truthCalibration(const Scenario& scenario);

struct PriorMapExportReport {
  std::size_t occupied_cells = 0;
  std::size_t free_cells = 0;
  map::PriorMapCalibration calibration;
};

/// Writes DIR/map.bt and DIR/calibration.yaml (each all-or-nothing; DIR is created).
PriorMapExportReport exportPriorMapTruth(const Scenario& scenario, const std::filesystem::path& dir,
                                         double resolution = 0.2);

}  // namespace brigade::sim
