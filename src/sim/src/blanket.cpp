#include "brigade/sim/blanket.hpp"

#include <cmath>

namespace brigade::sim {

Blanket::Blanket(BlanketParams params, double side_m, const RandomStream& stream)
    : params_(params), side_(side_m), stream_(stream) {}

void Blanket::setMagnets(bool rolling_energized, bool dropping_energized) {
  rolling_ = rolling_energized;
  dropping_ = dropping_energized;
  if (state_ == State::Rolled && !rolling_ && dropping_) state_ = State::Unrolled;
  if (attached() && !dropping_) {
    rolled_on_release_ = state_ == State::Rolled;  // it unrolls only while the dropping magnets hold it
    state_ = State::Falling;
    auto rng = stream_.child("release").at(0);
    yaw_rate_ = rng.normal(0.0, 0.3);
    crumple_ = rolled_on_release_ ? 1.0 : 0.85 + 0.15 * rng.uniform();
  }
}

void Blanket::step(double dt, const Pose3& carrier, const Eigen::Vector3d& carrier_velocity, const Eigen::Vector3d& rotor_position,
                   const Eigen::Vector3d& wind, const std::function<double(double, double)>& floor_z_at) {
  if (state_ == State::Landed) return;
  if (attached()) {
    // Hangs under the body; unrolled, its centre is half a side lower.
    const double drop = state_ == State::Unrolled ? side_ / 2 : 0.0;
    position_ = carrier * params_.offset - Eigen::Vector3d(0, 0, drop);
    velocity_ = carrier_velocity;
    yaw_ = yawOf(carrier);
    return;
  }
  auto rng = stream_.child("fall").at(steps_++);
  const double sway_decay = std::exp(-dt / 1.0);
  const double sway_kick = params_.sway_m_s * std::sqrt(1 - sway_decay * sway_decay);
  for (int k = 0; k < 2; ++k) sway_[k] = sway_decay * sway_[k] + sway_kick * rng.normal();
  const bool rolled = rolled_on_release_;
  Eigen::Vector3d target;
  target.head<2>() = params_.wind_coupling * wind.head<2>() + (rolled ? Eigen::Vector2d::Zero() : sway_);
  target.z() = -(rolled ? params_.rolled_terminal_speed_m_s : params_.flat_terminal_speed_m_s);
  // Downwash: a column under the rotors, fading with depth below them.
  const double below = rotor_position.z() - position_.z();
  if (below > 0 && (rotor_position - position_).head<2>().norm() < 1.0)
    target.z() -= params_.downwash_m_s * std::max(0.0, 1 - below / params_.downwash_depth_m);
  velocity_ += (target - velocity_) * (1 - std::exp(-dt / params_.drag_time_s));
  position_ += velocity_ * dt;
  yaw_ += yaw_rate_ * dt;
  const double floor = floor_z_at(position_.x(), position_.y());
  if (position_.z() <= floor + 0.01) {
    position_.z() = floor;
    velocity_.setZero();
    state_ = State::Landed;
  }
}

GroundCover Blanket::cover() const {
  GroundCover c;
  c.centre = position_.head<2>();
  c.yaw = yaw_;
  c.half_extents = rolled_on_release_ ? Eigen::Vector2d(side_ / 2, params_.rolled_width_m / 2)
                                      : Eigen::Vector2d(side_ / 2 * crumple_, side_ / 2 * crumple_);
  return c;
}

}  // namespace brigade::sim
