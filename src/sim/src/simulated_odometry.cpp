#include "brigade/sim/simulated_odometry.hpp"

#include <cmath>

#include "brigade/core/error.hpp"
#include "brigade/msgs/msgs.hpp"

namespace brigade::sim {

void SimulatedOdometryParams::visit(ParamVisitor& v) {
  v.value("rate_hz", rate_hz, "estimates per second", {.min = 0.5, .max = 200.0});
  v.value("scale_error", scale_error, "share by which horizontal increments are over-reported", {.min = -0.1, .max = 0.1});
  v.value("yaw_drift_rad_per_m", yaw_drift_rad_per_m, "systematic heading drift per metre travelled [rad/m]", {.min = -0.01, .max = 0.01});
  v.value("translation_noise_ratio", translation_noise_ratio, "sigma of a horizontal increment's error per metre of it", {.min = 0.0, .max = 0.5});
  v.value("yaw_noise_ratio", yaw_noise_ratio, "sigma of a heading increment's error per radian of it", {.min = 0.0, .max = 0.5});
  v.value("uav_z_drift_m_per_m", uav_z_drift_m_per_m, "UAVs: systematic z error per metre travelled [m/m]", {.min = -0.05, .max = 0.05});
  v.value("z_noise_ratio", z_noise_ratio, "sigma of a vertical increment's error per metre of it", {.min = 0.0, .max = 0.5});
}

SimulatedOdometry::SimulatedOdometry(Simulation& simulation, comm::InProcessNetwork& network, const std::string& robot,
                                     SimulatedOdometryParams params, const RandomStream& stream)
    : sim_(&simulation), network_(&network), robot_(robot), params_(params), stream_(stream), alive_(std::make_shared<bool>(true)) {
  const auto& robots = simulation.scenario().spec.robots;
  bool found = false;
  for (std::size_t i = 0; i < robots.size(); ++i)
    if (robots[i].name == robot) index_ = i, found = true;
  if (!found) throw Error("simulated odometry: the scenario has no robot '" + robot + "'");
  uav_ = robots[index_].loaded.kind == "uav";
  bus_ = std::make_unique<comm::Bus>(network, robot);
  last_truth_ = odom_ = simulation.truth(index_).pose;
  last_s_ = network.now().seconds();
  const Duration period = secondsToDuration(1.0 / params_.rate_hz);
  comm::scheduleEvery(network, robot, network.now() + period, period, [this, alive = std::weak_ptr<bool>(alive_)] {
    if (alive.lock()) step();
  });
}

SimulatedOdometry::~SimulatedOdometry() = default;

void SimulatedOdometry::step() {
  const auto truth = sim_->truth(index_);
  const double now_s = network_->now().seconds();
  const double dt = now_s - last_s_;
  last_s_ = now_s;
  // The true increment in the previous levelled body frame, then LOAM-like errors on it.
  const Eigen::Vector3d d = yawOnly(last_truth_).linear().transpose() * (truth.pose.translation() - last_truth_.translation());
  const double dyaw = angleDifference(yawOf(truth.pose), yawOf(last_truth_));
  const double horizontal = d.head<2>().norm(), travelled = d.norm();
  auto rng = stream_.at(steps_);
  Eigen::Vector3d e;
  e.x() = d.x() * (1 + params_.scale_error) + rng.normal(0, params_.translation_noise_ratio * horizontal);
  e.y() = d.y() * (1 + params_.scale_error) + rng.normal(0, params_.translation_noise_ratio * horizontal);
  e.z() = d.z() + (uav_ ? params_.uav_z_drift_m_per_m * travelled : 0.0) + rng.normal(0, params_.z_noise_ratio * std::abs(d.z()));
  const double eyaw = dyaw + params_.yaw_drift_rad_per_m * horizontal + rng.normal(0, params_.yaw_noise_ratio * std::abs(dyaw));
  // Held while crashed: no motion is measured, and the estimate says so.
  const bool reliable = !truth.crashed;
  if (!reliable) e.setZero();
  const double yaw_before = yawOf(odom_);
  const Eigen::Vector3d position = odom_.translation() + yawOnly(odom_).linear() * e;
  const RollPitchYaw rpy = rollPitchYawOf(truth.pose.linear());
  const double yaw = wrapAngle(yaw_before + (reliable ? eyaw : 0.0));
  odom_ = makePose(position.x(), position.y(), position.z(), rpy.roll, rpy.pitch, yaw);
  last_truth_ = truth.pose;

  msgs::Odometry m;
  m.header = {network_->now(), "odom"};
  m.child_frame_id = robot_ + "/base_link";
  m.pose = odom_;
  // The world velocity turned by the odometry's heading error, the yaw rate as measured.
  const double yaw_error = angleDifference(yaw, yawOf(truth.pose));
  m.linear_velocity = Eigen::AngleAxisd(yaw_error, Eigen::Vector3d::UnitZ()) * truth.velocity;
  m.angular_velocity = Eigen::Vector3d(0, 0, dt > 0 ? eyaw / dt : 0.0);
  m.reliable = reliable;
  // LOAM's nominal covariance (OdometryNode), inflated when unreliable.
  const double sp = reliable ? 0.02 : 1.0, sr = reliable ? 0.002 : 0.1;
  m.covariance.diagonal() << sp * sp, sp * sp, sp * sp, sr * sr, sr * sr, sr * sr;
  ++steps_;
  bus_->publish(robot_ + "/odom", std::move(m));
}

}  // namespace brigade::sim
