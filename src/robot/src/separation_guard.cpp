#include "brigade/robot/separation_guard.hpp"

#include <algorithm>
#include <cmath>

namespace brigade::robot {

SeparationGuard::SeparationGuard(comm::Bus& bus, std::string robot, GroundBox sector, std::vector<double> altitude_band,
                                 const map::NavGrid* navigation, SeparationGuardParams params)
    : bus_(&bus), robot_(std::move(robot)), sector_(std::move(sector)), band_(std::move(altitude_band)), navigation_(navigation), params_(params) {
  subscriptions_.push_back(bus.subscribe<msgs::HoldCommand>(robot_ + "/hold", [this](const msgs::HoldCommand& h) { hold_ = h; }));
  subscriptions_.push_back(bus.subscribe<msgs::TeamState>("team/state", [this](const msgs::TeamState& t) { team_ = t; }));
}

void SeparationGuard::watchPeers(const std::vector<std::string>& earlier, const std::vector<std::string>& later) {
  for (const auto& name : earlier)
    subscriptions_.push_back(bus_->subscribe<msgs::RobotState>(name + "/state", [this](const msgs::RobotState& r) { earlier_[r.robot] = r; }));
  for (const auto& name : later)
    subscriptions_.push_back(bus_->subscribe<msgs::RobotState>(name + "/state", [this](const msgs::RobotState& r) { later_[r.robot] = r; }));
}

std::vector<SeparationGuard::Peer> SeparationGuard::freshPeers(const std::map<std::string, msgs::RobotState>& reports, bool held_only) const {
  const Time now = bus_->now();
  std::vector<Peer> out;
  for (const auto& [name, r] : reports) {
    const double age = toSeconds(now - r.header.stamp);
    if (r.airborne && age <= params_.stale_s && (r.held || !held_only)) out.push_back({r.pose.translation() + r.velocity * age, r.velocity});
  }
  return out;
}

std::optional<Eigen::Vector3d> SeparationGuard::closestApproach(const std::vector<Peer>& peers, const Eigen::Vector3d& p,
                                                                const std::optional<Eigen::Vector3d>& velocity, double within) const {
  std::optional<Eigen::Vector3d> nearest;
  double best = within;
  for (const Peer& peer : peers) {
    // The closest approach within peer_predict_s.
    const Eigen::Vector3d rel = peer.position - p;
    const Eigen::Vector3d closing = peer.velocity - velocity.value_or(Eigen::Vector3d::Zero());
    const double t = closing.squaredNorm() > 1e-9 ? std::clamp(-rel.dot(closing) / closing.squaredNorm(), 0.0, params_.peer_predict_s) : 0.0;
    const double d = std::min(rel.norm(), (rel + closing * t).norm());
    if (d < best) best = d, nearest = peer.position;
  }
  return nearest;
}

std::vector<SeparationGuard::Peer> SeparationGuard::inTheOpen(std::vector<Peer> peers, const Eigen::Vector3d& p) const {
  std::erase_if(peers, [&](const Peer& peer) { return structureBetween(p, peer.position); });
  return peers;
}

bool SeparationGuard::structureBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  if (!navigation_) return false;
  const auto& g = navigation_->geometry();
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * g.resolution))));
  for (int i = 1; i < n; ++i) {
    const Eigen::Vector3i c = g.cellOf(a + (b - a) * (static_cast<double>(i) / n));
    if (g.contains(c) && navigation_->obstacle(c)) return true;
  }
  return false;
}

std::optional<Eigen::Vector3d> SeparationGuard::peerTooClose(const Eigen::Vector3d& p, const std::optional<Eigen::Vector3d>& velocity) const {
  return closestApproach(inTheOpen(freshPeers(earlier_), p), p, velocity, peer_hold_ ? params_.peer_release_distance_m : params_.peer_hold_distance_m);
}

std::optional<Eigen::Vector3d> SeparationGuard::nearestPeer(const Eigen::Vector3d& p) const {
  std::optional<Eigen::Vector3d> nearest;
  for (const Peer& peer : freshPeers(earlier_))
    if (!nearest || (peer.position - p).norm() < (*nearest - p).norm()) nearest = peer.position;
  return nearest;
}

bool SeparationGuard::blockedAt(const Eigen::Vector3d& p) const {
  if (!navigation_) return false;
  const Eigen::Vector3i c = navigation_->geometry().cellOf(p);
  return navigation_->geometry().contains(c) && navigation_->blocked(c);
}

bool SeparationGuard::besideStructure(const Eigen::Vector3d& p) const {
  if (!navigation_) return false;
  const Eigen::Vector3i c = navigation_->geometry().cellOf(p);
  if (!navigation_->geometry().contains(c)) return false;
  return navigation_->blocked(c) || navigation_->clearance(c) < navigation_->params().inflation_m + params_.hold_margin_m;
}

bool SeparationGuard::freeAlong(const Eigen::Vector3d& p, const Eigen::Vector3d& direction) const {
  if (!navigation_) return true;
  const double step = 0.5 * navigation_->geometry().resolution;
  for (double d = step; d <= params_.back_off_check_m; d += step)
    if (blockedAt(p + d * direction)) return false;
  return true;
}

bool SeparationGuard::teamLate() const {
  return !team_ || (bus_->now() - team_->header.stamp).count() * 1e-9 > params_.peer_after_s;
}

bool SeparationGuard::teamStale() const {
  return !team_ || (bus_->now() - team_->header.stamp).count() * 1e-9 > params_.stale_s;
}

msgs::VelocityCommand SeparationGuard::filter(const msgs::VelocityCommand& command, const Pose3& me,
                                              const std::optional<Eigen::Vector3d>& velocity) const {
  // Work in the map frame; "base_link" commands are in the yaw-aligned body frame.
  const bool body = command.header.frame_id.size() >= 9 && command.header.frame_id.compare(command.header.frame_id.size() - 9, 9, "base_link") == 0;
  const Eigen::Matrix3d yaw = yawOnly(me).linear();
  Eigen::Vector3d v = body ? Eigen::Vector3d(yaw * command.linear) : command.linear;
  double yaw_rate = command.yaw_rate;
  const Eigen::Vector3d p = me.translation();
  bool changed = false;

  // A hold that finds the UAV inside the inflation of structure (in a window) or just beside it
  // starts once it is clear of it (SeparationGuardParams::hold_margin_m): held there it waited
  // beside the jamb in the gusts, and the pull back to where the hold found it took one back into
  // the frame after it was out (default seed 7). FlyThrough, told it is held, backs out the way it
  // came meanwhile. A UAV a gust pushes into the inflation during a hold is still brought back.
  std::optional<Eigen::Vector3d> other;
  bool hold_now = false;
  bool by_peer = false;
  if (stationHold() && !teamStale()) {
    hold_now = true;
    for (const auto& r : team_->robots)
      if (r.robot == hold_->keep_clear_of) other = r.pose.translation();
    // The station's word is late: keep clear of the nearest earlier UAV as it reports itself (the
    // team state's positions of it are up to stale_s old; backing away from one, default seed 20's
    // held M210 flew 4 m towards the M600 below it). A braked UAV (no one to keep clear of) hovers.
    if (teamLate() && !hold_->keep_clear_of.empty())
      if (const auto nearest = nearestPeer(p)) other = nearest;
  } else if (teamLate()) {
    other = peerTooClose(p, velocity);
    hold_now = by_peer = other.has_value();
  }
  peer_hold_ = hold_now && teamLate();  // also a late station hold: it goes on as a peer hold when the word is stale
  // Not held itself, and the station's word late: brake (hover) for a later UAV held nearby.
  bool brake = false;
  if (!hold_now && teamLate())
    brake = hold_now = closestApproach(inTheOpen(freshPeers(later_, true), p), p, velocity,
                                       params_.peer_brake_distance_m + (peer_brake_ ? 0.5 : 0.0)).has_value();
  peer_brake_ = brake;
  const double back_off_within = by_peer ? std::max(params_.clear_distance_m, params_.peer_release_distance_m) : params_.clear_distance_m;
  if (hold_now && (hold_point_ || !besideStructure(p))) {
    yaw_rate = 0;
    const Time now = bus_->now();
    if (!hold_point_) {
      hold_point_ = p;
      hold_servo_ = control::PiServo{params_.hold_gain_1_s, params_.hold_gain_1_s * params_.hold_integral_1_s, params_.hold_speed_m_s, params_.hold_damping};
      last_hold_step_ = now;
    }
    v = hold_servo_(*hold_point_ - p, toSeconds(now - last_hold_step_), velocity.value_or(Eigen::Vector3d::Zero()));
    last_hold_step_ = now;
    if (other && (p - *other).norm() < back_off_within) {
      Eigen::Vector3d away = p - *other;
      away.z() *= 0.5;  // mostly sideways: climbing or sinking is slow
      if (away.norm() < 1e-3) away = Eigen::Vector3d::UnitZ();
      away.normalize();
      if (freeAlong(p, away)) {
        v = away * params_.back_off_speed_m_s;
        hold_point_ = p;
      }
    }
    changed = true;
  } else if (hold_point_.reset(); hold_now && other && (p - *other).norm() > 1e-3) {
    // Held beside structure (the hold waits until it is clear): the task's commands go on, but
    // not towards the UAV it must keep clear of. Passed as they were, a held M210 backed beside
    // the tower flew its leg on at 2 m/s to 2.1 m of the braked M600 (default seed 15).
    const Eigen::Vector3d away = (p - *other).normalized();
    const double closing = -v.dot(away);
    if (closing > 0) {
      v += closing * away;
      changed = true;
    }
  }
  if (!hold_point_ && teamStale()) {
    // No news of the team: stay in the sector and the band; drift back in when outside.
    auto clamp_axis = [&](double pos, double lo, double hi, double& vel) {
      if (pos < lo) {
        vel = std::max(vel, params_.return_speed_m_s);
        changed = true;
      } else if (pos > hi) {
        vel = std::min(vel, -params_.return_speed_m_s);
        changed = true;
      } else if (pos + vel * 1.0 < lo && vel < 0) {
        vel = lo - pos;  // a second from the edge: slow to reach it in about a second (not 0:
        changed = true;  // the tracker's corrections towards the edge must still get through,
      } else if (pos + vel * 1.0 > hi && vel > 0) {
        vel = hi - pos;  // or a gust carries it off, default seed 7's M600 into the AC unit)
        changed = true;
      }
    };
    if (!sector_.empty()) {
      clamp_axis(p.x(), sector_.min[0], sector_.max[0], v.x());
      clamp_axis(p.y(), sector_.min[1], sector_.max[1], v.y());
    }
    if (band_.size() == 2 && p.z() > band_[0] - 1.0) clamp_axis(p.z(), band_[0], band_[1], v.z());  // not while taking off or landing
  }
  if (!changed) return command;
  ++interventions_;
  msgs::VelocityCommand out = command;
  out.linear = body ? Eigen::Vector3d(yaw.transpose() * v) : v;
  out.yaw_rate = yaw_rate;
  return out;
}

}  // namespace brigade::robot
