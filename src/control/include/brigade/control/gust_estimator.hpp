#pragma once
// The gust at a UAV from its drift: the autopilot flies the commands behind its lag, and a share
// of the gust gets through its velocity loop into the position. A Kalman filter per map axis on
// [position, gust], the gust an Ornstein-Uhlenbeck process, corrected by the pose: the pose's
// noise is what a velocity from pose differences amplifies (0.06 m over 0.2 s is 0.4 m/s, over
// the 0.3 let through 1.4 m/s of gust), and the filter weighs it against the gust's own statistics.

#include <Eigen/Core>

#include "brigade/core/params.hpp"

namespace brigade::control {

struct GustEstimatorParams {
  double response = 0.3;             ///< share of a gust the velocity loop lets into the position
  double time_constant_s = 3.0;      ///< correlation time of gusts
  double gust_sigma_m_s = 2.0;       ///< standard deviation of a gust, per axis [m/s]
  double position_sigma_m = 0.06;    ///< pose noise, per axis [m]
  double model_sigma_m_s = 0.1;      ///< the autopilot's departure from its lag model [m/s]
  void visit(ParamVisitor& v) {
    v.value("response", response, "share of a gust the velocity loop lets through", {.min = 0.05, .max = 1.0});
    v.value("time_constant_s", time_constant_s, "correlation time of gusts [s]", positive<double>());
    v.value("gust_sigma_m_s", gust_sigma_m_s, "gust standard deviation per axis [m/s]", positive<double>());
    v.value("position_sigma_m", position_sigma_m, "pose noise per axis [m]", positive<double>());
    v.value("model_sigma_m_s", model_sigma_m_s, "velocity the lag model misses [m/s]", positive<double>());
  }
};

class GustEstimator {
 public:
  explicit GustEstimator(GustEstimatorParams params = {}) : params_(params) {}
  /// Advance by `dt` with the autopilot flying `flown` (map axes, the commands through its lag),
  /// then correct with the measured `position`. The first call only starts the filter there.
  void update(double dt, const Eigen::Vector3d& flown, const Eigen::Vector3d& position);
  /// Start over at `position` after `dt` seconds without updates (what was flown is not known: a
  /// guard overrode the commands), keeping the gust as predicted over them.
  void restartAt(double dt, const Eigen::Vector3d& position);
  /// The gust now (map axes, zero before the first update) [m/s].
  Eigen::Vector3d gust() const { return gust_; }

 private:
  GustEstimatorParams params_;
  bool started_ = false;
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero(), gust_ = Eigen::Vector3d::Zero();
  Eigen::Matrix2d cov_[3] = {Eigen::Matrix2d::Zero(), Eigen::Matrix2d::Zero(), Eigen::Matrix2d::Zero()};
};

}  // namespace brigade::control
