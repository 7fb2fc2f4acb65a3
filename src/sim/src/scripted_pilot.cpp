#include "brigade/sim/scripted_pilot.hpp"

#include <algorithm>
#include <cmath>

#include "brigade/msgs/msgs.hpp"

namespace brigade::sim {
namespace {
const Eigen::Vector2d kBuildingCentre(5.2, 5.6);
constexpr double kControlPeriod = 0.1;
}  // namespace

struct ScriptedPilots::Pilot {
  std::size_t robot = 0;
  std::string name;
  bool uav = true;
  int turn = 0;  ///< order among the UAVs (take-off spacing, height, radius)
  bool took_off = false;
  double orbit_start = -1;
  std::size_t waypoint = 0;
  std::unique_ptr<comm::Bus> bus;
};

ScriptedPilots::ScriptedPilots(Simulation& sim, comm::InProcessNetwork& network) : sim_(&sim), network_(&network) {
  int uavs = 0;
  for (std::size_t i = 0; i < sim.robotCount(); ++i) {
    auto p = std::make_unique<Pilot>();
    p->robot = i;
    p->name = sim.scenario().spec.robots[i].name;
    p->uav = sim.scenario().spec.robots[i].loaded.kind == "uav";
    if (p->uav) p->turn = uavs++;
    p->bus = std::make_unique<comm::Bus>(network, p->name);
    pilots_.push_back(std::move(p));
  }
}

ScriptedPilots::~ScriptedPilots() = default;

void ScriptedPilots::start() {
  const Duration period = secondsToDuration(kControlPeriod);
  for (auto& p : pilots_) {
    Pilot* raw = p.get();
    comm::scheduleEvery(*network_, p->name, network_->now() + period, period, [this, raw] { control(*raw); });
  }
}

void ScriptedPilots::control(Pilot& p) {
  const auto truth = sim_->truth(p.robot);
  if (truth.crashed) return;
  const double t = network_->now().seconds();
  const Eigen::Vector3d pos = truth.pose.translation();
  const double yaw = yawOf(truth.pose);
  msgs::VelocityCommand cmd;
  cmd.header = {network_->now(), "map"};
  if (p.uav) {
    const double takeoff_time = 5.0 + 15.0 * p.turn;
    if (t < takeoff_time) return;
    if (!p.took_off) {
      p.bus->publish(p.name + "/flight_mode", msgs::FlightModeCommand{{network_->now(), ""}, msgs::FlightModeCommand::Action::TakeOff});
      p.took_off = true;
      return;
    }
    if (!truth.airborne || pos.z() < 1.0) return;
    const double height = 6.0 + 3.0 * p.turn;
    const double radius = 16.0 + 2.0 * p.turn;
    const double speed = 2.5;
    Eigen::Vector2d target;
    Eigen::Vector2d feed_forward = Eigen::Vector2d::Zero();
    const Eigen::Vector2d rel = pos.head<2>() - kBuildingCentre;
    if (p.orbit_start < 0 && std::abs(pos.z() - height) < 0.5) p.orbit_start = t;
    if (p.orbit_start < 0) {
      target = pos.head<2>();  // climb in place first
    } else {
      const double angle = std::atan2(rel.y(), rel.x()) + speed / radius * kControlPeriod * 5;
      target = kBuildingCentre + radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      feed_forward = speed * Eigen::Vector2d(-std::sin(angle), std::cos(angle));
    }
    const Eigen::Vector2d horizontal = feed_forward + 0.6 * (target - pos.head<2>());
    cmd.linear = Eigen::Vector3d(horizontal.x(), horizontal.y(), std::clamp(0.8 * (height - pos.z()), -1.5, 1.5));
    const double face = std::atan2(-rel.y(), -rel.x());
    cmd.yaw_rate = std::clamp(1.5 * angleDifference(face, yaw), -0.8, 0.8);
  } else {
    // Through the annex entrance and inner door, then the door into the tower.
    static const Eigen::Vector2d route[] = {{-7.5, -1.0}, {-7.5, 2.6}, {-6.6, 4.8}, {-3.8, 4.8}, {-1.6, 4.8}, {1.5, 4.8}, {3.2, 2.8}};
    constexpr std::size_t kLegs = sizeof(route) / sizeof(route[0]);
    if (p.waypoint >= kLegs) {
      cmd.linear.setZero();
    } else {
      const Eigen::Vector2d to = route[p.waypoint] - pos.head<2>();
      if (to.norm() < 0.25) {
        ++p.waypoint;
        return;
      }
      const double err = angleDifference(std::atan2(to.y(), to.x()), yaw);
      cmd.yaw_rate = std::clamp(2.0 * err, -1.0, 1.0);
      // Turn in place when far off heading, so it passes doors straight.
      cmd.linear.x() = std::abs(err) > 0.3 ? 0.0 : std::min(0.7, 0.8 * to.norm());
    }
    cmd.header.frame_id = "base_link";
  }
  p.bus->publish(p.name + "/cmd_vel", cmd);
}

}  // namespace brigade::sim
