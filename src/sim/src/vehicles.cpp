#include "brigade/sim/vehicles.hpp"

#include <algorithm>
#include <cmath>

namespace brigade::sim {
namespace {
constexpr double kGravity = 9.81;

// One first-order-lag step towards `target`, with the change limited to max_rate * dt.
double lagTowards(double current, double target, double dt, double tau, double max_rate) {
  const double wanted = (target - current) * (1.0 - std::exp(-dt / tau));
  return current + std::clamp(wanted, -max_rate * dt, max_rate * dt);
}
}  // namespace

UavDynamics::UavDynamics(UavDynamicsParams params, const Eigen::Vector3d& position, double yaw)
    : params_(params), position_(position), yaw_(wrapAngle(yaw)) {}

void UavDynamics::command(const msgs::VelocityCommand& cmd) {
  if (mode_ != Mode::Flying) return;
  Eigen::Vector3d v = cmd.linear;
  if (cmd.header.frame_id == "base_link") v = Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()) * v;
  const double h = v.head<2>().norm();
  if (h > params_.max_horizontal_speed) v.head<2>() *= params_.max_horizontal_speed / h;
  v.z() = std::clamp(v.z(), -params_.max_vertical_speed, params_.max_vertical_speed);
  commanded_ = v;
  commanded_yaw_rate_ = std::clamp(cmd.yaw_rate, -params_.max_yaw_rate, params_.max_yaw_rate);
}

void UavDynamics::takeOff() {
  if (mode_ != Mode::Landed) return;
  mode_ = Mode::TakingOff;
  takeoff_target_z_ = position_.z() + params_.takeoff_height;
  hold_at_ = position_.head<2>();
}

void UavDynamics::land() {
  if (mode_ == Mode::Flying || mode_ == Mode::TakingOff) {
    mode_ = Mode::Landing;
    hold_at_ = position_.head<2>();
  }
}

void UavDynamics::step(double dt, const Eigen::Vector3d& gust, double ground_z) {
  if (mode_ == Mode::Landed) {
    velocity_.setZero();
    acceleration_.setZero();
    tilt_acceleration_.setZero();
    yaw_rate_ = 0;
    return;
  }
  Eigen::Vector3d target = commanded_;
  double target_yaw_rate = commanded_yaw_rate_;
  if (mode_ == Mode::TakingOff) {
    target = {0, 0, params_.takeoff_speed};
    target.head<2>() = params_.auto_hold_gain_1_s * (hold_at_ - position_.head<2>());
    target_yaw_rate = 0;
  } else if (mode_ == Mode::Landing) {
    target = {0, 0, -params_.landing_speed};
    target.head<2>() = params_.auto_hold_gain_1_s * (hold_at_ - position_.head<2>());
    target_yaw_rate = 0;
  }
  const Eigen::Vector3d before = velocity_;
  for (int k = 0; k < 3; ++k) {
    velocity_[k] = lagTowards(velocity_[k], target[k], dt, params_.time_constant_s, params_.max_acceleration);
  }
  acceleration_ = (velocity_ - before) / dt;
  const double tau = params_.attitude_time_constant_s;
  tilt_acceleration_ = tau > 0 ? Eigen::Vector3d(tilt_acceleration_ + (acceleration_ - tilt_acceleration_) * (1.0 - std::exp(-dt / tau)))
                               : acceleration_;
  yaw_rate_ = lagTowards(yaw_rate_, target_yaw_rate, dt, params_.time_constant_s, 4.0);
  position_ += (velocity_ + params_.gust_response * gust) * dt;
  yaw_ = wrapAngle(yaw_ + yaw_rate_ * dt);
  if (mode_ == Mode::TakingOff && position_.z() >= takeoff_target_z_) {
    mode_ = Mode::Flying;
    commanded_.setZero();
    commanded_yaw_rate_ = 0;
  }
  if (position_.z() <= ground_z) {
    position_.z() = ground_z;
    if (mode_ == Mode::Landing) {
      mode_ = Mode::Landed;
      velocity_.setZero();
      commanded_.setZero();
    } else if (velocity_.z() < 0) {
      velocity_.z() = 0;
    }
  }
}

Pose3 UavDynamics::pose() const {
  // Tilt to produce the horizontal acceleration: a forward acceleration pitches the nose down
  // (positive pitch, REP 103), a leftward one rolls right-side up (negative roll).
  const Eigen::Vector3d a_body = Eigen::AngleAxisd(-yaw_, Eigen::Vector3d::UnitZ()) * tilt_acceleration_;
  const double pitch = std::atan2(a_body.x(), kGravity);
  const double roll = -std::atan2(a_body.y(), kGravity);
  return makePose(position_.x(), position_.y(), position_.z(), roll, pitch, yaw_);
}

UgvDynamics::UgvDynamics(UgvDynamicsParams params, const Eigen::Vector3d& position, double yaw)
    : params_(params), position_(position), yaw_(wrapAngle(yaw)) {}

void UgvDynamics::command(const msgs::VelocityCommand& cmd) {
  commanded_speed_ = std::clamp(cmd.linear.x(), -params_.max_speed, params_.max_speed);
  commanded_yaw_rate_ = std::clamp(cmd.yaw_rate, -params_.max_yaw_rate, params_.max_yaw_rate);
}

void UgvDynamics::step(double dt, const std::function<double(double, double)>& floor_z_at) {
  speed_ = lagTowards(speed_, commanded_speed_, dt, params_.time_constant_s, params_.max_acceleration);
  yaw_rate_ = lagTowards(yaw_rate_, commanded_yaw_rate_, dt, params_.time_constant_s, 3.0);
  yaw_ = wrapAngle(yaw_ + yaw_rate_ * dt);
  position_.x() += speed_ * std::cos(yaw_) * dt;
  position_.y() += speed_ * std::sin(yaw_) * dt;
  position_.z() = floor_z_at(position_.x(), position_.y());
}

}  // namespace brigade::sim
