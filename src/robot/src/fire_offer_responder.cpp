#include "brigade/robot/fire_offer_responder.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "brigade/bt/factory.hpp"
#include "brigade/comm/action.hpp"
#include "brigade/tasks/task_types.hpp"

namespace brigade::robot {

void FireOfferResponderParams::visit(ParamVisitor& v) {
  v.value("facade_standoff_m", facade_standoff_m, "facade attack point out along the wall normal [m]", positive<double>());
  v.value("outdoor_height_m", outdoor_height_m, "blanket attack point above an outdoor fire [m]", positive<double>());
  v.value("indoor_standoff_m", indoor_standoff_m, "UGV attack point from an indoor fire [m]", positive<double>());
  v.value("min_water_l", min_water_l, "less water than this is none [l]", {.min = 0.0});
  v.value("claim_radius_m", claim_radius_m, "a track this close to a claimed fire is that fire [m]", positive<double>());
  v.value("ugv_floor", ugv_floor, "the floor the UGV drives on", {.min = 0});
  v.value("floor_height_m", floor_height_m, "height of one floor [m]", positive<double>());
}

namespace {
std::string point(const Eigen::Vector3d& p) { return fmt::format("{:.3f};{:.3f};{:.3f}", p.x(), p.y(), p.z()); }
}  // namespace

std::string FireOfferResponder::treeFor(bool uav, msgs::FireKind kind) {
  switch (kind) {
    case msgs::FireKind::Facade: return uav ? "OfferedFacadeFire" : "";
    case msgs::FireKind::Outdoor: return uav ? "OfferedOutdoorFire" : "";
    case msgs::FireKind::Indoor: return uav ? "OfferedIndoorFire" : "OfferedIndoorFireUgv";
    case msgs::FireKind::Unknown: break;
  }
  return "";
}

template <class Goal, class Result>
void FireOfferResponder::watchVertical(comm::Bus& bus, const char* task, bool& flag) {
  subscriptions_.push_back(bus.subscribe<comm::detail::GoalMessage<Goal>>(comm::detail::actionTopic(tasks::taskAction(robot_, task), "goal"),
                                                                        [&flag](const comm::detail::GoalMessage<Goal>&) { flag = true; }));
  subscriptions_.push_back(bus.subscribe<comm::detail::StatusMessage<Result>>(
      comm::detail::actionTopic(tasks::taskAction(robot_, task), "status", bus.host()), [&flag](const comm::detail::StatusMessage<Result>& m) {
        if (comm::isFinal(m.state)) flag = false;
      }));
}

FireOfferResponder::FireOfferResponder(comm::Bus& bus, std::string robot, bool uav, const std::filesystem::path& mission_file,
                                       planning::GlobalPlanner& planner, std::function<ResponderSituation()> situation,
                                       FireOfferResponderParams params)
    : bus_(&bus), robot_(std::move(robot)), uav_(uav), planner_(&planner), situation_(std::move(situation)), params_(params) {
  if (!mission_file.empty()) {
    bt::BehaviorTreeFactory factory;
    factory.registerBehaviorTreeFromFile(mission_file);
    for (const auto& id : factory.registeredBehaviorTrees()) trees_.insert(id);
  }
  // Claims: what this robot's own detection returned and what its own FireExtinguish went for
  // (the re-task mission's attack claims the fire too), as its task servers answered them.
  using DetectStatus = comm::detail::StatusMessage<tasks::FireDetection3DResult>;
  subscriptions_.push_back(bus.subscribe<DetectStatus>(
      comm::detail::actionTopic(tasks::taskAction(robot_, "fire_detection_3d"), "status", bus.host()), [this](const DetectStatus& m) {
        if (m.state == comm::GoalState::Succeeded && m.result && m.result->found) claim(m.result->fire.fire_id, m.result->fire.position);
      }));
  using ExtinguishGoal = comm::detail::GoalMessage<tasks::FireExtinguishGoal>;
  subscriptions_.push_back(bus.subscribe<ExtinguishGoal>(
      comm::detail::actionTopic(tasks::taskAction(robot_, "fire_extinguish"), "goal"), [this](const ExtinguishGoal& g) {
        extinguishing_ = true;
        target_ = g.goal.fire_position;
        claim(0, target_);
      }));
  using ExtinguishStatus = comm::detail::StatusMessage<tasks::FireExtinguishResult>;
  subscriptions_.push_back(bus.subscribe<ExtinguishStatus>(
      comm::detail::actionTopic(tasks::taskAction(robot_, "fire_extinguish"), "status", bus.host()), [this](const ExtinguishStatus& m) {
        if (!comm::isFinal(m.state)) return;
        if (m.state == comm::GoalState::Succeeded && extinguishing_) out_at_.push_back(target_);
        extinguishing_ = false;
      }));
  // Taking off or landing: an award would halt it half-way (and the resumed TakeOff would find
  // the robot already flying).
  watchVertical<tasks::TakeOffGoal, tasks::TakeOffResult>(bus, "take_off", taking_off_);
  watchVertical<tasks::LandGoal, tasks::LandResult>(bus, "land", landing_);
  subscriptions_.push_back(bus.subscribe<msgs::FireOffer>("team/fire_offer", [this](const msgs::FireOffer& offer) {
    answers_.push_back(bid(offer));
    bus_->publish(robot_ + "/fire_bid", answers_.back());
  }));
}

void FireOfferResponder::claim(std::uint32_t id, const Eigen::Vector3d& p) {
  if (id != 0) claimed_ids_.insert(id);
  claimed_at_.push_back(p);
}

msgs::FireDetection FireOfferResponder::flagged(msgs::FireDetection track) const {
  auto near = [&](const std::vector<Eigen::Vector3d>& at) {
    for (const auto& p : at)
      if ((p - track.position).norm() <= params_.claim_radius_m) return true;
    return false;
  };
  track.claimed = claimed_ids_.count(track.fire_id) > 0 || near(claimed_at_);
  track.out = near(out_at_);
  return track;
}

std::optional<Eigen::Vector3d> FireOfferResponder::wallNormal(const Eigen::Vector3d& fire) const {
  const map::NavGrid& grid = planner_->grid();
  const auto& g = grid.geometry();
  Eigen::Vector3d at = fire;
  if (grid.is2D()) at.z() = g.origin.z() + 0.5 * g.resolution;  // the UGV's slice has one layer
  // Directions whose first 1.5 m meets an obstacle point into the wall; their mean, reversed,
  // is the outward normal (the directions along the wall cancel out).
  constexpr int kDirections = 16;
  Eigen::Vector3d into = Eigen::Vector3d::Zero();
  for (int k = 0; k < kDirections; ++k) {
    const double a = 2.0 * std::numbers::pi * k / kDirections;
    const Eigen::Vector3d d(std::cos(a), std::sin(a), 0.0);
    for (double r = 0.5 * g.resolution; r <= 1.5; r += 0.5 * g.resolution) {
      const Eigen::Vector3i c = g.cellOf(at + r * d);
      if (g.contains(c) && grid.obstacle(c)) {
        into += d;
        break;
      }
    }
  }
  if (into.norm() < 1e-6) return std::nullopt;
  return -into.normalized();
}

msgs::FireBid FireOfferResponder::bid(const msgs::FireOffer& offer) const {
  msgs::FireBid b;
  b.header = {bus_->now(), "map"};
  b.robot = robot_;
  b.offer_id = offer.offer_id;
  auto refuse = [&](std::string why) {
    b.refused = true;
    b.refusal = std::move(why);
    return b;
  };
  const ResponderSituation s = situation_();
  if (extinguishing_) return refuse("busy: in the middle of a FireExtinguish");
  if (taking_off_ || landing_) return refuse(taking_off_ ? "busy: taking off" : "busy: landing");
  if (s.retasked) return refuse("busy: on a re-task already");
  if (!s.ready) return refuse("not ready");
  if (uav_ && !s.mission_running) return refuse("no mission running");
  if (uav_ && !s.airborne) return refuse("on the ground");
  // Our own report while our own mission runs: that mission may still go for it (the UGV sees
  // a fire through a door before it drives to the inspection point that attacks it).
  if (offer.reported_by == robot_) return refuse("reported it myself: my own mission may still go for it");
  const bool blanket = offer.kind == msgs::FireKind::Outdoor;
  if (offer.kind == msgs::FireKind::Unknown) return refuse("unknown fire kind");
  if (blanket ? s.blankets <= 0 : s.water_l < params_.min_water_l) return refuse(blanket ? "no blanket" : "no water");
  if (!uav_ && (offer.kind != msgs::FireKind::Indoor || offer.floor != params_.ugv_floor))
    return refuse(fmt::format("the UGV attacks indoor fires on floor {} only", params_.ugv_floor));
  // A UGV's inspection round goes through doors and narrow rooms: halting it half-way for a
  // fire its own round may reach costs more than it gains, so it takes offers once it is done.
  if (!uav_ && s.mission_running) return refuse("busy: a UGV takes offers once its own mission is done");
  b.tree_id = treeFor(uav_, offer.kind);
  if (b.tree_id.empty() || !trees_.count(b.tree_id)) return refuse(fmt::format("no tree {} in the mission file", b.tree_id.empty() ? "for the kind" : b.tree_id));

  // The attack point: above an outdoor fire; out along the wall's normal otherwise (facing it).
  Eigen::Vector3d attack = offer.position;
  double facing = 0;
  if (blanket) {
    attack.z() += params_.outdoor_height_m;
  } else {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    if (const auto w = wallNormal(offer.position)) n = *w;
    else n = Eigen::Vector3d(s.position.x() - offer.position.x(), s.position.y() - offer.position.y(), 0.0);  // no wall seen: from our side
    if (n.norm() < 1e-6) n = Eigen::Vector3d::UnitX();
    n.normalize();
    attack += (uav_ ? params_.facade_standoff_m : params_.indoor_standoff_m) * n;
    facing = std::atan2(-n.y(), -n.x());
  }
  if (!uav_) attack.z() = s.position.z();
  if (s.sector) {
    const auto& [lo, hi] = *s.sector;
    if ((attack.head<2>().array() < lo.array()).any() || (attack.head<2>().array() > hi.array()).any())
      return refuse(fmt::format("the attack point ({:.1f}, {:.1f}) lies outside my sector", attack.x(), attack.y()));
  }
  const planning::PlannedPath path = planner_->plan(s.position, attack);
  if (!path.found) return refuse("no path: " + path.failure);
  b.path_cost_m = path.length_m;
  b.inputs = {{"attack_point", point(path.goal_snapped ? path.goal : attack)}, {"facing", fmt::format("{:.4f}", facing)}};
  return b;
}

}  // namespace brigade::robot
