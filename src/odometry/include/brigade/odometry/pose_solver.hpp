#pragma once
// One pose increment from point-to-line and point-to-plane matches (Ceres, Huber loss), and the
// information the matches carry per direction, for degeneracy detection and LOAM's solution
// remapping (Zhang, Kaess and Singh, ICRA 2016: keep the prediction along unconstrained
// directions instead of whatever the solver drifts to).

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/angles.hpp"

namespace brigade::odometry {

/// Matches are expressed around a centre c (the sensor's guessed position): point q = p - c.
struct LineMatch {
  Eigen::Vector3d q;         ///< query point, transformed by the guess, minus the centre
  Eigen::Vector3d a, b;      ///< two points of the target line, minus the centre
};
struct PlaneMatch {
  Eigen::Vector3d q;
  Eigen::Vector3d normal;    ///< unit
  double offset = 0;         ///< n . x + offset = 0 on the plane (x relative to the centre)
};
/// The body's up axis as the guess has it and as the IMU says it should be (roll/pitch only).
struct GravityPrior {
  Eigen::Vector3d guessed_up;
  Eigen::Vector3d measured_up;
  double weight = 0;
};

struct PoseIncrement {
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();     ///< angle-axis about the centre
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Matrix3d translation_information = Eigen::Matrix3d::Zero();  ///< sum of J_t^T J_t
  Eigen::Matrix3d rotation_information = Eigen::Matrix3d::Zero();     ///< [m^2]
  int matches = 0;
  double final_cost = 0;
};

PoseIncrement solvePoseIncrement(const std::vector<LineMatch>& lines, const std::vector<PlaneMatch>& planes,
                                 const std::optional<GravityPrior>& gravity, double huber_m, int max_iterations);

/// Applies an increment about `centre` on the left of `guess`: x -> R(w) (x - c) + c + t.
Pose3 applyIncrement(const PoseIncrement& inc, const Eigen::Vector3d& centre, const Pose3& guess);

}  // namespace brigade::odometry
