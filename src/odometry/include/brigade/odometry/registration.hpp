#pragma once
// Registration of two clouds without rings (any scanner, any order): point-to-plane ICP on
// voxelised clouds, coarse to fine, with target normals from local PCA and a Huber loss. This is
// what `brigade register` runs; LOAM's ring-based features need the scan structure this mode
// does without.

#include <vector>

#include <Eigen/Core>

#include "brigade/core/angles.hpp"
#include "brigade/core/params.hpp"

namespace brigade::odometry {

struct RegistrationParams {
  std::vector<double> voxel_m{1.0, 0.5, 0.25, 0.15};           ///< one ICP stage per voxel size
  std::vector<double> max_correspondence_m{3.0, 1.5, 0.75, 0.4};
  int iterations_per_stage = 15;
  int normal_neighbours = 10;
  double planarity_min = 0.3;        ///< 1 - smallest/middle eigenvalue ratio: drop non-planar targets
  double huber_m = 0.1;
  double converged_translation_m = 1e-4;
  double converged_rotation_rad = 1e-5;
  double min_fitness = 0.3;          ///< share of matched source points for a registration to count
  void visit(ParamVisitor& v);
};

struct RegistrationResult {
  Pose3 target_from_source = Pose3::Identity();
  double fitness = 0;      ///< share of source points with a match within the last stage's distance
  double rmse_m = 0;       ///< point-to-plane RMS over those matches
  int iterations = 0;
  std::size_t source_points = 0, target_points = 0;  ///< after dropping points at the origin
  /// The last stage matched at least `min_fitness` of the source (else the clouds do not overlap
  /// where the guess put them, and the transform is not to be trusted).
  bool converged = false;
};

/// Points at the origin (no return) and non-finite points are dropped first.
RegistrationResult registerClouds(const std::vector<Eigen::Vector3f>& source, const std::vector<Eigen::Vector3f>& target,
                                  const Pose3& initial_target_from_source, const RegistrationParams& params = {});

}  // namespace brigade::odometry
