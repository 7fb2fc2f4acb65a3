#include "brigade/robot/bus_platform.hpp"


namespace brigade::robot {

BusPlatform::BusPlatform(comm::Bus& bus, std::string robot, bool is_uav, BusPlatformParams params)
    : bus_(&bus), robot_(std::move(robot)), is_uav_(is_uav), params_(params), poses_(bus, robot_) {
  if (is_uav_) {
    subscriptions_.push_back(bus.subscribe<msgs::FlightStatus>(robot_ + "/flight_status", [this](const msgs::FlightStatus& m) {
      flight_ = m;
      if (!m.airborne()) landing_ = false;
    }));
    subscriptions_.push_back(bus.subscribe<msgs::Odometry>(robot_ + "/odom", [this](const msgs::Odometry&) { idleHold(); }));
  }
  // The mean wind changes slowly: the last one relayed stands through a communication outage.
  subscriptions_.push_back(bus.subscribe<msgs::TeamState>("team/state", [this](const msgs::TeamState& t) {
    if (t.wind_samples > 0) wind_ = t.wind;
  }));
}

tasks::PlatformState BusPlatform::state() const {
  tasks::PlatformState s;
  s.airborne = is_uav_ && flight_ && flight_->airborne();
  s.wind = wind_;
  s.held = guard_ && guard_->held();
  s.overridden = guard_ && guard_->overriding();
  const auto latest = poses_.latest();
  if (!latest) return s;
  s.pose = latest->pose;
  s.stamp = latest->header.stamp;
  s.localized = (bus_->now() - latest->header.stamp).count() * 1e-9 <= params_.max_pose_age_s &&
                poses_.health() != msgs::LocalizationHealth::Lost;
  const Time before = latest->header.stamp - std::chrono::nanoseconds(static_cast<std::int64_t>(params_.velocity_span_s * 1e9));
  if (const auto earlier = poses_.at(before, 0.5 * params_.velocity_span_s))
    s.velocity = (latest->pose.translation() - earlier->translation()) / params_.velocity_span_s;
  return s;
}

void BusPlatform::idleHold() {
  const auto s = state();
  if (!s.airborne || !s.localized || landing_ || toSeconds(bus_->now() - last_command_) < params_.idle_hold_after_s) {
    idle_at_.reset();
    return;
  }
  const Time now = bus_->now();
  if (!idle_at_) {
    idle_at_ = s.pose.translation();
    idle_servo_ = control::PiServo{params_.idle_hold_gain_1_s, params_.idle_hold_gain_1_s * params_.idle_hold_integral_1_s,
                                   params_.idle_hold_speed_m_s, params_.idle_hold_damping};
    idle_step_ = now;
  }
  msgs::VelocityCommand c;
  c.header = {now, "map"};
  c.linear = idle_servo_(*idle_at_ - s.pose.translation(), toSeconds(now - idle_step_), s.velocity.value_or(Eigen::Vector3d::Zero()));
  idle_step_ = now;
  publish(c);
}

void BusPlatform::sendVelocity(const msgs::VelocityCommand& command) {
  last_command_ = bus_->now();
  idle_at_.reset();
  publish(command);
}

void BusPlatform::publish(const msgs::VelocityCommand& command) {
  if (guard_) {
    const auto s = state();
    if (s.localized && s.airborne) {
      bus_->publish(robot_ + "/cmd_vel", guard_->filter(command, s.pose, s.velocity));
      return;
    }
  }
  bus_->publish(robot_ + "/cmd_vel", command);
}

void BusPlatform::sendFlightMode(msgs::FlightModeCommand::Action action) {
  msgs::FlightModeCommand c;
  c.header = {bus_->now(), robot_ + "/base_link"};
  c.action = action;
  last_command_ = bus_->now();
  if (action == msgs::FlightModeCommand::Action::Land) landing_ = true;
  bus_->publish(robot_ + "/flight_mode", c);
}

}  // namespace brigade::robot
