#pragma once
// One scan against a map with the filter's own weighting: a static robot, so every iteration
// jitters the particles with the fixed-deviation terms (shrinking), weighs them against the same
// scan and resamples. What `brigade localize` runs; no separate search algorithm.

#include <optional>

#include <Eigen/Geometry>

#include "brigade/localization/localizer.hpp"

namespace brigade::localization {

struct ScanLocalizationOptions {
  /// Start from a guess (spread by `init_sigma`) or, when `global`, from the free space in `box`.
  Pose4 init;
  Pose4 init_sigma{1.0, 1.0, 0.5, 0.3};
  bool global = false;
  std::optional<Eigen::AlignedBox3d> box;
  int iterations = 60;
  /// Jitter as multiples of the N_* deviations, shrinking geometrically from the first to the
  /// last iteration: wide enough to leave a wrong start, fine enough to end within a cell.
  double start_jitter = 8.0;
  double end_jitter = 0.2;
  /// A global start keeps all its particles for this many iterations before halving them.
  int global_hold_iterations = 10;
};

struct ScanLocalizationResult {
  Pose4 pose;
  double score = 0;  ///< mean over the scan's points of the likelihood at `pose`, 0..1
  Estimate estimate;
  int iterations = 0;
};

ScanLocalizationResult localizeScan(Localizer& localizer, const PreparedScan& scan,
                                    const ScanLocalizationOptions& options);

}  // namespace brigade::localization
