#include "brigade/station/station.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "brigade/core/log.hpp"

namespace brigade::station {

void StationParams::visit(ParamVisitor& v) {
  v.value("min_uav_separation_m", min_uav_separation_m, "minimum distance between airborne UAVs [m]", positive<double>());
  v.value("release_margin_m", release_margin_m, "a hold ends this far beyond the hold distance [m]", {.min = 0.0});
  v.value("hold_margin_m", hold_margin_m, "holding starts this far beyond the minimum separation [m]", {.min = 0.0});
  v.value("brake_release_margin_m", brake_release_margin_m, "a braked UAV moves on this far beyond the hold distance [m]", {.min = 0.0});
  v.value("predict_s", predict_s, "separations are judged on the closest approach within this [s]", {.min = 0.0, .max = 10.0});
  v.value("brake_earlier_uav", brake_earlier_uav, "hover the earlier UAV of a held pair while they are within the hold distance");
  v.value("deadlock_s", deadlock_s, "a held pair that gets no farther apart in this long swaps who yields [s] (0: never)", {.min = 0.0});
  v.value("swap_s", swap_s, "a swap lasts at least this long, then until the pair is apart [s]", {.min = 0.0});
  v.value("takeoff_clear_height_m", takeoff_clear_height_m, "height at which a UAV out of the zone frees it [m]", positive<double>());
  v.value("relay_hz", relay_hz, "team state relay rate [Hz]", positive<double>());
  v.value("wind_window_s", wind_window_s, "anemometer readings averaged over [s]", positive<double>());
  v.value("supervise_hz", supervise_hz, "launch and separation checks per second [Hz]", positive<double>());
  v.value("stale_s", stale_s, "a robot's state older than this is not used [s]", positive<double>());
  v.value("resend_s", resend_s, "unanswered goals and go orders are sent again after [s]", positive<double>());
  v.value("retask", retask, "offer the fires nobody attacks and award the cheapest bid");
  v.value("fire_merge_m", fire_merge_m, "fire reports this close are one fire [m]", positive<double>());
  v.value("unattended_after_s", unattended_after_s, "a fire nobody claims this long is offered [s]", {.min = 0.0});
  v.value("bid_window_s", bid_window_s, "bids are taken this long after an offer [s]", positive<double>());
  v.value("reoffer_s", reoffer_s, "an offer nobody took is made again after [s]", positive<double>());
  v.value("floor_height_m", floor_height_m, "height of one floor, for the offer's floor [m]", positive<double>());
}

namespace {
std::string point(const Eigen::Vector3d& p) { return fmt::format("{:.3f};{:.3f};{:.3f}", p.x(), p.y(), p.z()); }
}  // namespace

Station::Station(comm::Bus& bus, std::vector<StationRobot> robots, StationParams params)
    : bus_(&bus), params_(params), wind_(params_.wind_window_s), alive_(std::make_shared<bool>(true)) {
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
    subscriptions_.push_back(bus.subscribe<msgs::FireBid>(name + "/fire_bid", [this, name](const msgs::FireBid& b) {
      for (auto& inc : incidents_)
        if (inc.state == Incident::State::Offered && inc.offer_id == b.offer_id && b.robot == name) inc.bids[name] = b;
    }));
    robots_.push_back(std::move(t));
  }
  subscriptions_.push_back(bus.subscribe<msgs::Wind>("station/wind", [this](const msgs::Wind& w) { wind_.add(w); }));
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
  const Tracked* t = tracked(robot);
  return t && t->launched;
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
  // Where the candidate takes off from: the one before it must be past the hold distance from
  // there too, or it leaves the zone (where separation is not checked) already too close (default
  // seed 2: the second M210 came out of the zone 2.5 m from the first, just north of it).
  const auto own = states_.find(candidate.spec.name);
  const double clear_of_start = params_.min_uav_separation_m + params_.hold_margin_m;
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
    if (own != states_.end() && (p - own->second.pose.translation()).norm() < clear_of_start) return false;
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

  // Separation: the later UAV of a pair that comes too close is held until they are apart (it
  // backs away from the earlier one). The earlier one is braked (hovers) while it is within the
  // hold distance of a UAV held for it: backing off at 0.8 m/s, the later one could not get out of
  // the way of one flying at 2 m/s (default seed 2: an M210 on its way home flew to 1.2 m of the
  // other one, held on its facade sweep). Released a little beyond the hold distance, it moves on
  // in steps while the later one keeps backing off.
  const double hold_at = params_.min_uav_separation_m + params_.hold_margin_m;
  // The pair's separation now and its closest approach within predict_s, from the reported
  // positions and velocities carried to now: released at the release distance, two UAVs whose
  // ways crossed flew at each other again and were held too late (default seed 19, 1.7 m).
  struct Apart {
    double closest_m;  ///< at t in [0, predict_s]; t = 0 is now
  };
  const Time now_t = bus_->now();
  auto airborneApart = [&](const Tracked& a, const Tracked& b) -> std::optional<Apart> {
    if (!a.spec.uav || !b.spec.uav || !fresh(a.spec.name) || !fresh(b.spec.name)) return std::nullopt;
    const auto& sa = states_.at(a.spec.name);
    const auto& sb = states_.at(b.spec.name);
    if (!sa.airborne || !sb.airborne || inTakeoffZone(sa.pose.translation()) || inTakeoffZone(sb.pose.translation())) return std::nullopt;
    auto carried = [&](const msgs::RobotState& s) { return Eigen::Vector3d(s.pose.translation() + s.velocity * std::max(0.0, toSeconds(now_t - s.header.stamp))); };
    const Eigen::Vector3d pa = carried(sa), pb = carried(sb);
    const Eigen::Vector3d dp = pa - pb, dv = sa.velocity - sb.velocity;
    const double t = dv.squaredNorm() > 1e-9 ? std::clamp(-dp.dot(dv) / dv.squaredNorm(), 0.0, params_.predict_s) : 0.0;
    const double closest = (dp + dv * t).norm();
    if (closest < hold_at && structure_between_ && structure_between_(pa, pb)) return std::nullopt;
    return Apart{closest};
  };
  std::vector<bool> was_ordered(robots_.size());
  for (std::size_t j = 0; j < robots_.size(); ++j) was_ordered[j] = robots_[j].held_for.has_value() || robots_[j].braked_for.has_value();
  // Swaps end after swap_s once the pair is apart.
  const double now_s = now_t.seconds();
  for (auto it = swapped_.begin(); it != swapped_.end();) {
    const Tracked *a = tracked(it->first.first), *b = tracked(it->first.second);
    const auto d = a && b ? airborneApart(*a, *b) : std::nullopt;
    if (now_s >= it->second && (!d || d->closest_m > hold_at + params_.release_margin_m)) {
      logger("station")->info("{} and {}: apart, {} goes first again", it->first.first, it->first.second, it->first.first);
      it = swapped_.erase(it);
    } else {
      ++it;
    }
  }
  for (std::size_t j = 0; j < robots_.size(); ++j) {
    Tracked& b = robots_[j];
    if (!b.spec.uav || !fresh(b.spec.name)) continue;
    std::optional<std::string> closest;
    double closest_d = 1e9;
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      if (i == j || !yieldsTo(j, i)) continue;
      const auto d = airborneApart(robots_[i], b);
      if (d && d->closest_m < closest_d) {
        closest_d = d->closest_m;
        closest = robots_[i].spec.name;
      }
    }
    if (closest && closest_d < hold_at) {
      // Held, it keeps clear of the nearest: held for the M600, an M210 backed away from it
      // towards the other M210 coming out of its window (default seed 18).
      if (!b.held_for) {
        ++stats_.holds;
        logger("station")->info("{}: held ({:.1f} m from {} within {} s)", b.spec.name, closest_d, *closest, params_.predict_s);
      } else if (*b.held_for != *closest) {
        logger("station")->info("{}: held for {} now ({:.1f} m within {} s)", b.spec.name, *closest, closest_d, params_.predict_s);
      }
      b.held_for = closest;
    } else if (b.held_for && (!closest || closest_d > hold_at + params_.release_margin_m)) {
      b.held_for.reset();
    }
  }
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Tracked& a = robots_[i];
    if (!a.spec.uav || a.held_for || !params_.brake_earlier_uav) {
      a.braked_for.reset();
      continue;
    }
    std::optional<std::string> by;
    for (std::size_t j = 0; j < robots_.size() && !by; ++j) {
      if (j == i || !yieldsTo(j, i) || !robots_[j].held_for) continue;  // held for any UAV: held for another, it may still be close to this one
      const auto d = airborneApart(a, robots_[j]);
      const double release = a.braked_for == robots_[j].spec.name ? hold_at + params_.brake_release_margin_m : hold_at;
      if (d && d->closest_m < release) by = robots_[j].spec.name;
    }
    if (by && !a.braked_for) logger("station")->info("{}: braked (near {}, which is held)", a.spec.name, *by);
    a.braked_for = by;
  }
  // Deadlocks: a UAV held for one braked for it that gets no farther from it swaps with it.
  for (std::size_t j = 0; j < robots_.size(); ++j) {
    Tracked& b = robots_[j];
    Tracked* i = b.held_for ? tracked(*b.held_for) : nullptr;
    const auto d = i && i->braked_for == b.spec.name ? airborneApart(*i, b) : std::nullopt;
    if (!d || params_.deadlock_s <= 0) {
      b.waiting_since_s = -1;
      continue;
    }
    const double apart = (states_.at(i->spec.name).pose.translation() - states_.at(b.spec.name).pose.translation()).norm();
    if (b.waiting_since_s < 0 || apart > b.waiting_apart_m + 0.5) {
      b.waiting_since_s = now_s;
      b.waiting_apart_m = apart;
    } else if (now_s - b.waiting_since_s > params_.deadlock_s) {
      const auto key = swapKey(static_cast<std::size_t>(i - robots_.data()), j);
      if (swapped_.erase(key) == 0) swapped_[key] = now_s + params_.swap_s;
      ++stats_.swaps;
      logger("station")->info("{}: held {:.0f} s {:.1f} m from {}, which waits for it: {} goes first", b.spec.name, now_s - b.waiting_since_s,
                              apart, i->spec.name, b.spec.name);
      b.waiting_since_s = -1;
      b.held_for.reset();
      i->braked_for.reset();
    }
  }
  for (std::size_t j = 0; j < robots_.size(); ++j) {
    Tracked& b = robots_[j];
    if (!b.held_for && !b.braked_for && !was_ordered[j]) continue;
    msgs::HoldCommand h;
    h.header = {bus_->now(), "station"};
    h.robot = b.spec.name;
    h.hold = b.held_for || b.braked_for;  // repeated while it lasts: a lost order must not leave a UAV free
    if (b.held_for) h.keep_clear_of = *b.held_for;  // braked: no one to back away from, it hovers
    bus_->publish(b.spec.name + "/hold", h);
  }
  if (params_.retask) retask();
}

std::pair<std::string, std::string> Station::swapKey(std::size_t i, std::size_t j) const {
  return {robots_[std::min(i, j)].spec.name, robots_[std::max(i, j)].spec.name};
}

bool Station::yieldsTo(std::size_t i, std::size_t j) const { return (i > j) != (swapped_.count(swapKey(i, j)) > 0); }

const Station::Tracked* Station::tracked(const std::string& name) const {
  const auto it = std::find_if(robots_.begin(), robots_.end(), [&](const Tracked& t) { return t.spec.name == name; });
  return it == robots_.end() ? nullptr : &*it;
}

Station::Tracked* Station::tracked(const std::string& name) {
  return const_cast<Tracked*>(static_cast<const Station&>(*this).tracked(name));
}

void Station::retask() {
  const double now = bus_->now().seconds();
  // The reports, merged: each joins the nearest fire within fire_merge_m, or starts one.
  for (auto& inc : incidents_) inc.claimed = inc.out = false;
  for (const auto& [key, f] : fires_) {
    Incident* best = nullptr;
    double best_d = params_.fire_merge_m;
    for (auto& inc : incidents_) {
      const double d = (inc.position - f.position).norm();
      if (d <= best_d) best_d = d, best = &inc;
    }
    if (!best) {
      incidents_.emplace_back();
      best = &incidents_.back();
      best->position = f.position;
      best->reported_by = f.robot;
    }
    if (f.covariance.trace() < best->position_trace && best->state == Incident::State::Watching) {
      best->position = f.position;  // the best estimate, until it is offered
      best->position_trace = f.covariance.trace();
    }
    if (best->kind == msgs::FireKind::Unknown) best->kind = f.kind;
    best->claimed = best->claimed || f.claimed;
    best->out = best->out || f.out;
  }
  for (std::size_t i = 0; i < incidents_.size(); ++i) {
    Incident& inc = incidents_[i];
    if (inc.state == Incident::State::Awarded || inc.state == Incident::State::Attended) continue;
    if (inc.claimed || inc.out) {  // a robot's mission goes for it (or it is out): not ours to give
      inc.state = Incident::State::Attended;
      continue;
    }
    if (inc.unclaimed_since < 0) inc.unclaimed_since = now;
    if (inc.state == Incident::State::Watching && now - inc.unclaimed_since >= params_.unattended_after_s && now >= inc.next_offer_at) {
      msgs::FireOffer offer;
      offer.header = {bus_->now(), "map"};
      offer.offer_id = inc.offer_id = ++next_offer_id_;
      offer.kind = inc.kind;
      offer.floor = static_cast<int>(std::floor(std::max(0.0, inc.position.z()) / params_.floor_height_m));
      offer.position = inc.position;
      offer.reported_by = inc.reported_by;
      offer.needs = inc.kind == msgs::FireKind::Outdoor ? msgs::FireOffer::Payload::Blanket : msgs::FireOffer::Payload::Water;
      inc.state = Incident::State::Offered;
      inc.offered_at = now;
      inc.bids.clear();
      ++stats_.offers;
      bus_->publish("team/fire_offer", offer);
      logger("station")->log(inc.offers_made++ == 0 ? spdlog::level::info : spdlog::level::debug, "offer {}: {} fire at ({:.1f}, {:.1f}, {:.1f}) reported by {}", offer.offer_id, static_cast<int>(offer.kind),
                              offer.position.x(), offer.position.y(), offer.position.z(), offer.reported_by);
    } else if (inc.state == Incident::State::Offered && now - inc.offered_at >= params_.bid_window_s) {
      award(i);
    }
  }
}

void Station::award(std::size_t index) {
  Incident& inc = incidents_[index];
  const double now = bus_->now().seconds();
  // The cheapest bid from a robot with the payload for the fire (its last state says so); ties
  // go to the robot's name (the map's order), so the award is the same on every run.
  const msgs::FireBid* best = nullptr;
  Tracked* winner = nullptr;
  std::size_t bids = 0;
  for (const auto& [name, b] : inc.bids) {
    if (b.refused) continue;
    const auto st = states_.find(name);
    if (st != states_.end() && (inc.kind == msgs::FireKind::Outdoor ? !st->second.has_blanket : st->second.water_litres <= 0)) continue;
    Tracked* t = tracked(name);
    if (!t) continue;
    ++bids;
    if (!best || b.path_cost_m < best->path_cost_m) best = &b, winner = t;
  }
  if (!best) {
    inc.state = Incident::State::Watching;
    inc.next_offer_at = now + params_.reoffer_s;
    logger("station")->log(inc.offers_made == 1 ? spdlog::level::info : spdlog::level::debug, "offer {}: no bid, offered again in {:.0f} s", inc.offer_id, params_.reoffer_s);
    return;
  }
  StationAward a;
  a.offer_id = inc.offer_id;
  a.robot = best->robot;
  a.reported_by = inc.reported_by;
  a.tree_id = best->tree_id;
  a.kind = inc.kind;
  a.fire = inc.position;
  a.time_s = now;
  a.path_cost_m = best->path_cost_m;
  a.bids = bids;
  const std::size_t award_index = stats_.awards.size();
  stats_.awards.push_back(a);
  inc.state = Incident::State::Awarded;

  msgs::MissionGoal goal;
  goal.tree_file = winner->spec.mission.tree_file;
  goal.tree_id = best->tree_id;
  goal.inputs = winner->spec.mission.inputs;  // home and landing zone, as the robot's own mission has them
  goal.inputs.emplace_back("fire", point(inc.position));
  for (const auto& kv : best->inputs) goal.inputs.push_back(kv);
  logger("station")->info("offer {}: awarded to {} ({:.1f} m, {} bids), tree {}", a.offer_id, a.robot, a.path_cost_m, bids, a.tree_id);
  MissionClient::Callbacks cb;
  cb.on_state = [this, award_index, alive = alive_](comm::GoalState s) {
    if (*alive && s == comm::GoalState::Active) stats_.awards[award_index].accepted = true;
  };
  cb.on_result = [this, index, award_index, alive = alive_](comm::GoalState s, const std::optional<msgs::MissionResult>&) {
    if (!*alive) return;
    StationAward& aw = stats_.awards[award_index];
    if (s == comm::GoalState::Rejected || (s == comm::GoalState::Lost && !aw.accepted)) {
      aw.failed = true;  // the fire goes back to the pool
      Incident& i = incidents_[index];
      i.state = Incident::State::Watching;
      i.next_offer_at = bus_->now().seconds() + params_.reoffer_s;
      logger("station")->warn("offer {}: {} did not take the award", aw.offer_id, aw.robot);
    }
  };
  winner->client->sendGoal(goal, std::move(cb), secondsToDuration(params_.resend_s));
}

void Station::relay() {
  msgs::TeamState team;
  team.header = {bus_->now(), "map"};
  for (const auto& [name, s] : states_)
    if (fresh(name)) team.robots.push_back(s);
  for (const auto& [key, f] : fires_) team.fires.push_back(f);
  wind_.fill(team);
  bus_->publish("team/state", std::move(team));
}

}  // namespace brigade::station
