#include "brigade/control/gust_estimator.hpp"

#include <cmath>

namespace brigade::control {

void GustEstimator::update(double dt, const Eigen::Vector3d& flown, const Eigen::Vector3d& position) {
  const double r = params_.position_sigma_m * params_.position_sigma_m;
  if (!started_) {
    position_ = position;
    gust_.setZero();
    for (auto& c : cov_) c << r, 0, 0, params_.gust_sigma_m_s * params_.gust_sigma_m_s;
    started_ = true;
    return;
  }
  if (!(dt > 0)) return;
  const double a = std::exp(-dt / params_.time_constant_s);
  const double k = params_.response;
  Eigen::Matrix2d F;
  F << 1, k * dt, 0, a;
  Eigen::Matrix2d Q = Eigen::Matrix2d::Zero();
  Q(0, 0) = params_.model_sigma_m_s * params_.model_sigma_m_s * dt * dt;
  Q(1, 1) = params_.gust_sigma_m_s * params_.gust_sigma_m_s * (1 - a * a);
  for (int i = 0; i < 3; ++i) {
    // Predict.
    Eigen::Vector2d x(position_[i] + (flown[i] + k * gust_[i]) * dt, a * gust_[i]);
    Eigen::Matrix2d P = F * cov_[i] * F.transpose() + Q;
    // Correct with the position.
    const double s = P(0, 0) + r;
    const Eigen::Vector2d K = P.col(0) / s;
    x += K * (position[i] - x[0]);
    P -= K * P.row(0);
    position_[i] = x[0];
    gust_[i] = x[1];
    cov_[i] = 0.5 * (P + P.transpose());
  }
}

void GustEstimator::restartAt(double dt, const Eigen::Vector3d& position) {
  if (!started_) return update(0, Eigen::Vector3d::Zero(), position);
  const double a = dt > 0 ? std::exp(-dt / params_.time_constant_s) : 1.0;
  const double prior = params_.gust_sigma_m_s * params_.gust_sigma_m_s;
  position_ = position;
  gust_ *= a;
  for (auto& c : cov_) c << params_.position_sigma_m * params_.position_sigma_m, 0, 0, a * a * c(1, 1) + prior * (1 - a * a);
}

}  // namespace brigade::control
