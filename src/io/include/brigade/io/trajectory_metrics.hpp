#pragma once
// Trajectory error metrics that reproduce evo (MichaelGrupp/evo) to the last digits: APE with
// Umeyama alignment, RPE over path-length deltas with consecutive pairs chosen along the
// estimate, timestamp association by nearest stamp within 0.01 s.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "brigade/io/trajectory.hpp"

namespace brigade::io {

/// numpy's conventions: std is the population standard deviation, median averages the middle two.
struct ErrorStatistics {
  std::size_t count = 0;
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0, sse = 0;
};
ErrorStatistics errorStatistics(std::vector<double> errors);

/// y = scale * R x + t minimising the squared distances (Umeyama 1991). Throws brigade::Error
/// when the points are degenerate (fewer than two independent directions).
struct Alignment {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;
};
Alignment umeyamaAlignment(const std::vector<Eigen::Vector3d>& from,
                           const std::vector<Eigen::Vector3d>& to, bool with_scale = false);

/// Keeps the poses whose stamps match: every stamp of the shorter trajectory is paired with the
/// nearest stamp of the longer one (first on ties) if within `max_diff` seconds, as evo does.
/// Returns the two reduced trajectories in the order given. Throws when nothing matches.
std::pair<Trajectory, Trajectory> associateByTime(const Trajectory& ref, const Trajectory& est,
                                                  double max_diff = 0.01, double est_offset = 0.0);

enum class AlignMode { None, SE3, Sim3 };

struct ApeResult {
  ErrorStatistics stats;
  std::vector<double> errors;
  Alignment alignment;
};
/// Translation APE of `est` against `ref` (same length), after aligning `est` onto `ref`.
ApeResult absolutePoseError(const Trajectory& ref, const Trajectory& est, AlignMode align);

struct RpeResult {
  ErrorStatistics stats;
  std::vector<double> errors;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
};
/// Translation RPE over consecutive pairs `delta_m` metres of path apart (path measured on the
/// estimate unless `pairs_from_reference`), unaligned. Throws when no pair is found.
RpeResult relativePoseError(const Trajectory& ref, const Trajectory& est, double delta_m,
                            bool pairs_from_reference = false);

}  // namespace brigade::io
