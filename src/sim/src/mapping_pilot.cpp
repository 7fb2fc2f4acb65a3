#include "brigade/sim/mapping_pilot.hpp"

#include <algorithm>
#include <cmath>

#include "brigade/core/error.hpp"
#include "brigade/msgs/msgs.hpp"

namespace brigade::sim {

namespace {
constexpr double kControlPeriod = 0.1;

// Through the annex entrance and inner door into the tower, round the tower's ground floor and
// through its inner door, back to the annex, round its north part and out (the doors' centres:
// entrance x -7.5, annex inner door y 4.8, tower door y 4.8, tower inner door y 7.9).
const std::vector<Eigen::Vector2d>& ugvRoute() {
  static const std::vector<Eigen::Vector2d> route{
      {-7.5, -1.0}, {-7.5, 2.6}, {-6.6, 4.8}, {-3.8, 4.8}, {-1.6, 4.8}, {1.5, 4.8}, {3.0, 2.6},  {8.2, 2.4},
      {8.2, 7.9},   {6.8, 7.9},  {3.6, 7.9},  {2.2, 9.3},  {2.2, 6.0},  {1.5, 4.8}, {-1.6, 4.8}, {-3.8, 4.8},
      {-2.4, 2.4},  {-2.4, 8.8}, {-6.6, 8.8}, {-8.8, 8.8}, {-8.8, 5.5}, {-6.6, 4.8}, {-7.5, 2.6}, {-7.5, -1.0},
      {-7.2, -7.0}};
  return route;
}
}  // namespace

void MappingFlightParams::visit(ParamVisitor& v) {
  v.value("uav", uav, "the UAV that flies (empty: the scenario's first UAV)");
  v.values("heights_m", heights_m, "loop heights above the ground, in flight order [m]", {.min = 1.0, .max = 60.0});
  v.value("radius_m", radius_m, "radius of the loops round the building's centre [m]", positive<double>());
  v.value("centre", centre, "the building's centre (x, y; z ignored) [m]");
  v.value("speed_m_s", speed_m_s, "speed along the loops [m/s]", {.min = 0.1, .max = 10.0});
  v.value("climb_m_s", climb_m_s, "climb rate between loops [m/s]", {.min = 0.1, .max = 5.0});
  v.value("overfly_height_m", overfly_height_m, "height of a last pass over the roof (0: none) [m]", {.min = 0.0, .max = 80.0});
  v.value("takeoff_delay_s", takeoff_delay_s, "wait before take-off [s]", {.min = 0.0});
  v.value("drive_ugv", drive_ugv, "drive the UGV through the ground floor too");
  v.check(!heights_m.empty(), "heights_m", "needs at least one height");
}

struct MappingPilots::Pilot {
  std::size_t robot = 0;
  std::string name;
  bool uav = true;
  std::unique_ptr<comm::Bus> bus;
  // UAV
  enum class Phase { Wait, TakeOff, Climb, Loop, Cross, Done } phase = Phase::Wait;
  std::size_t level = 0;
  double swept = 0, last_angle = 0;
  Eigen::Vector2d cross_to = Eigen::Vector2d::Zero();
  // UGV
  std::size_t waypoint = 0;
  bool done() const { return uav ? phase == Phase::Done : waypoint >= ugvRoute().size(); }
};

MappingPilots::MappingPilots(Simulation& sim, comm::InProcessNetwork& network, MappingFlightParams params)
    : sim_(&sim), network_(&network), params_(std::move(params)) {
  bool have_uav = false;
  for (std::size_t i = 0; i < sim.robotCount(); ++i) {
    const auto& spec = sim.scenario().spec.robots[i];
    const bool uav = spec.loaded.kind == "uav";
    if (uav && (have_uav || (!params_.uav.empty() && spec.name != params_.uav))) continue;
    if (!uav && !params_.drive_ugv) continue;
    auto p = std::make_unique<Pilot>();
    p->robot = i;
    p->name = spec.name;
    p->uav = uav;
    p->bus = std::make_unique<comm::Bus>(network, p->name);
    have_uav |= uav;
    pilots_.push_back(std::move(p));
  }
  if (!params_.uav.empty() && !have_uav) throw Error("mapping flight: the scenario has no UAV named '" + params_.uav + "'");
  if (pilots_.empty()) throw Error("mapping flight: the scenario has no robot to map with");
}

MappingPilots::~MappingPilots() = default;

void MappingPilots::start() {
  const Duration period = secondsToDuration(kControlPeriod);
  for (auto& p : pilots_) {
    Pilot* raw = p.get();
    comm::scheduleEvery(*network_, p->name, network_->now() + period, period, [this, raw] { control(*raw); });
  }
}

bool MappingPilots::finished() const {
  return std::all_of(pilots_.begin(), pilots_.end(), [](const auto& p) { return p->done(); });
}

double MappingPilots::progress() const {
  double worst = 1.0;
  for (const auto& p : pilots_) {
    double f;
    if (p->uav) {
      const double levels = static_cast<double>(params_.heights_m.size()) + (params_.overfly_height_m > 0 ? 1.0 : 0.0);
      f = p->phase == Pilot::Phase::Done ? 1.0
          : p->phase == Pilot::Phase::Cross ? (levels - 0.5) / levels
                                            : (static_cast<double>(p->level) + std::min(1.0, p->swept / (2 * kPi))) / levels;
    } else {
      f = static_cast<double>(p->waypoint) / static_cast<double>(ugvRoute().size());
    }
    worst = std::min(worst, f);
  }
  return worst;
}

void MappingPilots::control(Pilot& p) {
  const auto truth = sim_->truth(p.robot);
  if (truth.crashed || p.done()) {
    if (!p.uav || p.phase == Pilot::Phase::Done) {
      msgs::VelocityCommand stop;
      stop.header = {network_->now(), p.uav ? "map" : "base_link"};
      p.bus->publish(p.name + "/cmd_vel", stop);
    }
    return;
  }
  if (p.uav)
    flyUav(p, truth, network_->now().seconds());
  else
    driveUgv(p, truth);
}

void MappingPilots::flyUav(Pilot& p, const Simulation::Truth& truth, double t) {
  using Phase = Pilot::Phase;
  const Eigen::Vector3d pos = truth.pose.translation();
  const Eigen::Vector2d centre = params_.centre.head<2>();
  const Eigen::Vector2d rel = pos.head<2>() - centre;
  const double angle = std::atan2(rel.y(), rel.x());
  msgs::VelocityCommand cmd;
  cmd.header = {network_->now(), "map"};
  switch (p.phase) {
    case Phase::Wait:
      if (t >= params_.takeoff_delay_s) {
        p.bus->publish(p.name + "/flight_mode", msgs::FlightModeCommand{{network_->now(), ""}, msgs::FlightModeCommand::Action::TakeOff});
        p.phase = Phase::TakeOff;
      }
      return;
    case Phase::TakeOff:
      if (!truth.airborne || pos.z() < 1.0) return;
      p.phase = Phase::Climb;
      [[fallthrough]];
    case Phase::Climb:
    case Phase::Loop: {
      const double height = params_.heights_m[p.level];
      if (p.phase == Phase::Climb && std::abs(pos.z() - height) < 0.3) {
        p.phase = Phase::Loop;
        p.swept = 0;
        p.last_angle = angle;
      }
      if (p.phase == Phase::Loop) {
        p.swept += std::abs(angleDifference(angle, p.last_angle));
        p.last_angle = angle;
        if (p.swept >= 2 * kPi) {
          ++p.level;
          if (p.level >= params_.heights_m.size()) {
            p.phase = params_.overfly_height_m > 0 ? Phase::Cross : Phase::Done;
            p.cross_to = centre - rel;  // the opposite side, over the roof
          } else {
            p.phase = Phase::Climb;
          }
          return;
        }
      }
      // Along the loop (counter-clockwise), pulled onto the circle, climbing between loops.
      const double speed = p.phase == Phase::Loop ? params_.speed_m_s : 0.5 * params_.speed_m_s;
      const double ahead = angle + speed / params_.radius_m * kControlPeriod * 5;
      const Eigen::Vector2d target = centre + params_.radius_m * Eigen::Vector2d(std::cos(ahead), std::sin(ahead));
      const Eigen::Vector2d feed_forward = speed * Eigen::Vector2d(-std::sin(ahead), std::cos(ahead));
      const Eigen::Vector2d horizontal = feed_forward + 0.6 * (target - pos.head<2>());
      cmd.linear = Eigen::Vector3d(horizontal.x(), horizontal.y(),
                                   std::clamp(0.8 * (height - pos.z()), -params_.climb_m_s, params_.climb_m_s));
      break;
    }
    case Phase::Cross: {
      // Up first, then straight over the roof to the far side.
      const Eigen::Vector2d to = p.cross_to - pos.head<2>();
      const bool high = pos.z() > params_.overfly_height_m - 0.5;
      if (high && to.norm() < 0.5) {
        p.phase = Phase::Done;
        return;
      }
      const Eigen::Vector2d v = high ? Eigen::Vector2d(to.normalized() * std::min(params_.speed_m_s, 0.8 * to.norm()))
                                     : Eigen::Vector2d::Zero();
      cmd.linear = Eigen::Vector3d(v.x(), v.y(), std::clamp(0.8 * (params_.overfly_height_m - pos.z()), -params_.climb_m_s,
                                                            params_.climb_m_s));
      break;
    }
    case Phase::Done:
      return;
  }
  const double face = std::atan2(-rel.y(), -rel.x());
  cmd.yaw_rate = std::clamp(1.5 * angleDifference(face, yawOf(truth.pose)), -0.5, 0.5);
  p.bus->publish(p.name + "/cmd_vel", cmd);
}

void MappingPilots::driveUgv(Pilot& p, const Simulation::Truth& truth) {
  const auto& route = ugvRoute();
  const Eigen::Vector3d pos = truth.pose.translation();
  const double yaw = yawOf(truth.pose);
  msgs::VelocityCommand cmd;
  cmd.header = {network_->now(), "base_link"};
  const Eigen::Vector2d to = route[p.waypoint] - pos.head<2>();
  if (to.norm() < 0.25) {
    ++p.waypoint;
    return;
  }
  const double err = angleDifference(std::atan2(to.y(), to.x()), yaw);
  cmd.yaw_rate = std::clamp(2.0 * err, -0.8, 0.8);
  // Turn in place when far off heading, so it passes doors straight.
  cmd.linear.x() = std::abs(err) > 0.3 ? 0.0 : std::min(0.6, 0.8 * to.norm());
  p.bus->publish(p.name + "/cmd_vel", cmd);
}

}  // namespace brigade::sim
