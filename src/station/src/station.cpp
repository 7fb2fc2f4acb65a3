#include "brigade/station/station.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "brigade/core/log.hpp"

namespace brigade::station {

void StationParams::visit(ParamVisitor& v) {
  v.value("min_uav_separation_m", min_uav_separation_m, "minimum distance between airborne UAVs [m]", positive<double>());
  v.value("release_margin_m", release_margin_m, "a hold ends this far beyond the hold distance [m]", {.min = 0.0});
  v.value("hold_margin_m", hold_margin_m, "holding starts this far beyond the minimum separation [m]", {.min = 0.0});
  v.value("takeoff_clear_height_m", takeoff_clear_height_m, "height at which a UAV out of the zone frees it [m]", positive<double>());
  v.value("relay_hz", relay_hz, "team state relay rate [Hz]", positive<double>());
  v.value("supervise_hz", supervise_hz, "launch and separation checks per second [Hz]", positive<double>());
  v.value("stale_s", stale_s, "a robot's state older than this is not used [s]", positive<double>());
  v.value("resend_s", resend_s, "unanswered goals and go orders are sent again after [s]", positive<double>());
}

Station::Station(comm::Bus& bus, std::vector<StationRobot> robots, StationParams params)
    : bus_(&bus), params_(params), alive_(std::make_shared<bool>(true)) {
  for (auto& r : robots) {
    Tracked t;
    t.spec = std::move(r);
    t.client = std::make_unique<MissionClient>(bus, t.spec.name + "/mission");
    const std::string name = t.spec.name;
    subscriptions_.push_back(bus.subscribe<msgs::RobotState>(name + "/state", [this, name](const msgs::RobotState& s) { states_[name] = s; }));
    subscriptions_.push_back(bus.subscribe<msgs::FireDetection>(name + "/fires", [this](const msgs::FireDetection& f) {
      const auto key = std::make_pair(f.robot, f.fire_id);
      if (!fires_.count(key)) ++stats_.fires_reported;
      fires_[key] = f;
    }));
    robots_.push_back(std::move(t));
  }
}

Station::~Station() { *alive_ = false; }

void Station::every(double hz, void (Station::*fn)()) {
  bus_->callAfter(secondsToDuration(1.0 / hz), [this, hz, fn, alive = alive_] {
    if (!*alive) return;
    (this->*fn)();
    every(hz, fn);
  });
}

void Station::start() {
  if (started_) return;
  started_ = true;
  previous_launch_s_ = bus_->now().seconds();
  for (auto& t : robots_) sendGoal(t);
  every(params_.supervise_hz, &Station::supervise);
  every(params_.relay_hz, &Station::relay);
}

bool Station::launched(const std::string& robot) const {
  for (const auto& t : robots_)
    if (t.spec.name == robot) return t.launched;
  return false;
}

bool Station::fresh(const std::string& robot) const {
  const auto it = states_.find(robot);
  return it != states_.end() && bus_->now().seconds() - it->second.header.stamp.seconds() <= params_.stale_s;
}

void Station::sendGoal(Tracked& t) {
  t.goal_pending = true;
  t.last_send_s = bus_->now().seconds();
  MissionClient::Callbacks cb;
  Tracked* raw = &t;
  cb.on_state = [raw](comm::GoalState s) {
    if (s == comm::GoalState::Active) raw->goal_accepted = true;
  };
  cb.on_result = [raw](comm::GoalState s, const std::optional<msgs::MissionResult>& r) {
    raw->goal_pending = false;
    if (s == comm::GoalState::Lost) return;  // sent again by supervise()
    raw->done = true;
    if (s == comm::GoalState::Rejected)
      logger("station")->warn("{}: mission {} not accepted", raw->spec.name, raw->spec.mission.tree_file);
    else
      logger("station")->info("{}: mission ended: {} {}", raw->spec.name, r ? r->status : "", r ? r->message : "");
  };
  t.client->sendGoal(t.spec.mission, std::move(cb), secondsToDuration(params_.resend_s));
}

bool Station::inTakeoffZone(const Eigen::Vector3d& p) const {
  return hasTakeoffZone() && (p.head<2>().array() >= params_.takeoff_min.array()).all() &&
         (p.head<2>().array() <= params_.takeoff_max.array()).all();
}

bool Station::takeoffZoneFree(const Tracked& candidate) const {
  for (const auto& o : robots_) {
    if (&o == &candidate || !o.spec.uav || !o.launched || o.done) continue;
    const auto it = states_.find(o.spec.name);
    if (it == states_.end() || !fresh(o.spec.name)) return false;  // no news of the last one to take off: wait
    const Eigen::Vector3d p = it->second.pose.translation();
    if (!it->second.airborne) {
      if (bus_->now().seconds() - o.launch_time_s < 120.0) return false;  // about to take off
      continue;                                                          // never took off: not in the way
    }
    // Airborne: it holds the zone until it has left it (no zone: until it has climbed clear).
    if (hasTakeoffZone() ? inTakeoffZone(p) : p.z() < params_.takeoff_clear_height_m) return false;
  }
  return true;
}

void Station::launch(Tracked& t) {
  msgs::MissionCommand go;
  go.header = {bus_->now(), "station"};
  go.robot = t.spec.name;
  go.action = msgs::MissionCommand::Action::Start;
  bus_->publish(t.spec.name + "/mission/go", go);
  if (!t.launched) {
    t.launched = true;
    t.launch_time_s = bus_->now().seconds();
    previous_launch_s_ = t.launch_time_s;
    stats_.launches.push_back({t.spec.name, t.launch_time_s});
    logger("station")->info("{}: launched at {:.1f} s", t.spec.name, t.launch_time_s);
  }
}

void Station::supervise() {
  const double now = bus_->now().seconds();
  for (auto& t : robots_) {
    if (!t.goal_accepted && !t.goal_pending && !t.done) sendGoal(t);
    // The go is idempotent: repeat it for a while in case a message was lost.
    if (t.launched && now - t.launch_time_s < 30.0 && now - t.last_send_s >= params_.resend_s) {
      t.last_send_s = now;
      launch(t);
    }
  }
  while (next_launch_ < robots_.size()) {
    Tracked& t = robots_[next_launch_];
    if (t.done) {  // rejected: skip it
      ++next_launch_;
      continue;
    }
    const auto it = states_.find(t.spec.name);
    const bool ready = it != states_.end() && fresh(t.spec.name) && it->second.ready;
    if (now < previous_launch_s_ + t.spec.launch_delay_s || !t.goal_accepted || !ready) break;
    if (t.spec.uav && !takeoffZoneFree(t)) break;
    launch(t);
    t.last_send_s = now;
    ++next_launch_;
    break;  // one launch per check
  }

  // Separation: the later UAV of a pair that comes too close is held until they are apart.
  for (std::size_t j = 0; j < robots_.size(); ++j) {
    Tracked& b = robots_[j];
    if (!b.spec.uav || !fresh(b.spec.name)) continue;
    const auto& sb = states_.at(b.spec.name);
    std::optional<std::string> closest;
    double closest_d = 1e9;
    for (std::size_t i = 0; i < j; ++i) {
      const Tracked& a = robots_[i];
      if (!a.spec.uav || !fresh(a.spec.name)) continue;
      const auto& sa = states_.at(a.spec.name);
      if (!sa.airborne || !sb.airborne || inTakeoffZone(sa.pose.translation()) || inTakeoffZone(sb.pose.translation())) continue;
      const double d = (sa.pose.translation() - sb.pose.translation()).norm();
      if (d < closest_d) {
        closest_d = d;
        closest = a.spec.name;
      }
    }
    const double hold_at = params_.min_uav_separation_m + params_.hold_margin_m;
    msgs::HoldCommand h;
    h.header = {bus_->now(), "station"};
    h.robot = b.spec.name;
    if (!b.held_for && closest && closest_d < hold_at) {
      b.held_for = closest;
      h.hold = true;
      h.keep_clear_of = *closest;
      ++stats_.holds;
      bus_->publish(b.spec.name + "/hold", h);
      logger("station")->info("{}: held ({:.1f} m from {})", b.spec.name, closest_d, *closest);
    } else if (b.held_for && (!closest || closest_d > hold_at + params_.release_margin_m)) {
      b.held_for.reset();
      h.hold = false;
      bus_->publish(b.spec.name + "/hold", h);
    } else if (b.held_for) {
      h.hold = true;  // repeated: a lost order must not leave a UAV free
      h.keep_clear_of = *b.held_for;
      bus_->publish(b.spec.name + "/hold", h);
    }
  }
}

void Station::relay() {
  msgs::TeamState team;
  team.header = {bus_->now(), "map"};
  for (const auto& [name, s] : states_)
    if (fresh(name)) team.robots.push_back(s);
  for (const auto& [key, f] : fires_) team.fires.push_back(f);
  bus_->publish("team/state", std::move(team));
}

}  // namespace brigade::station
