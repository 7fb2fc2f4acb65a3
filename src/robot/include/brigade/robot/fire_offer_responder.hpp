#pragma once
// The robot's side of re-tasking (issue 13): which of its confirmed fires its mission goes for
// (claimed: a FireDetection3D of its own returned it, or its FireExtinguish went for it; out:
// that FireExtinguish succeeded), and its answer to the station's offers on "team/fire_offer":
// a bid on "<robot>/fire_bid" with the length of its own global planner's path to its attack
// point for the fire, or a refusal saying why.
//
// The trees it bids with, by convention fixed IDs in its mission file (common.xml has them):
// a UAV runs OfferedFacadeFire (water), OfferedOutdoorFire (blanket) or OfferedIndoorFire (water,
// through a window; none ships yet), the UGV OfferedIndoorFireUgv (its hose, on its floor). Each
// takes "fire", "attack_point" and "facing" ("x;y;z", "x;y;z", radians) on its root blackboard.
//
// It bids only when ready, with its mission running (a UAV: airborne), not re-tasked already,
// not in the middle of a FireExtinguish, with the payload for the kind and a tree for it.

#include <filesystem>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "brigade/comm/bus.hpp"
#include "brigade/core/params.hpp"
#include "brigade/msgs/mission.hpp"
#include "brigade/planning/global_planner.hpp"

namespace brigade::robot {

struct FireOfferResponderParams {
  double facade_standoff_m = 2.5;   ///< the missions' facade attack point, out along the wall normal
  double outdoor_height_m = 3.0;    ///< the blanket's attack point above the fire (FireOutsideMission)
  double indoor_standoff_m = 1.5;   ///< the UGV's hose distance from an indoor fire
  double min_water_l = 0.5;         ///< less water than this is no water
  double claim_radius_m = 2.0;      ///< a track this close to a claimed fire is that fire
  int ugv_floor = 0;                ///< the floor the UGV drives on
  double floor_height_m = 5.0;      ///< the tower's floors are every 5 m (arena.yaml)
  void visit(ParamVisitor& v);
};

/// What the responder needs to know of its robot when an offer comes.
struct ResponderSituation {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< localized, "map"
  bool ready = false;
  bool airborne = false;
  bool mission_running = false;
  bool retasked = false;  ///< a re-task mission runs already (its own is suspended)
  double water_l = 0;
  int blankets = 0;
  /// The robot's sector from the team file (x, y), if it has one: the team keeps UAVs apart by
  /// sectors, so a UAV takes only fires it can attack from inside its own.
  std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> sector;
};

class FireOfferResponder {
 public:
  /// `planner` is the robot's own global planner (shared with GoToGoal on the same host) and
  /// must outlive the responder. `mission_file` (empty: none) says which Offered* trees exist.
  FireOfferResponder(comm::Bus& bus, std::string robot, bool uav, const std::filesystem::path& mission_file,
                     planning::GlobalPlanner& planner, std::function<ResponderSituation()> situation,
                     FireOfferResponderParams params = {});
  FireOfferResponder(const FireOfferResponder&) = delete;
  FireOfferResponder& operator=(const FireOfferResponder&) = delete;

  /// `track` with `claimed` and `out` set (for <robot>/fires).
  msgs::FireDetection flagged(msgs::FireDetection track) const;
  /// The answer to `offer` now (what the offer subscription publishes).
  msgs::FireBid bid(const msgs::FireOffer& offer) const;
  bool extinguishing() const { return extinguishing_; }
  /// The tree this robot would run for `kind` (empty: none for its platform).
  static std::string treeFor(bool uav, msgs::FireKind kind);
  /// Every answer given, in order.
  const std::vector<msgs::FireBid>& answers() const { return answers_; }

 private:
  /// The wall normal at `fire` from the grid's obstacles around it (horizontal, unit), or none.
  std::optional<Eigen::Vector3d> wallNormal(const Eigen::Vector3d& fire) const;
  void claim(std::uint32_t id, const Eigen::Vector3d& p);

  comm::Bus* bus_;
  std::string robot_;
  bool uav_;
  planning::GlobalPlanner* planner_;
  std::function<ResponderSituation()> situation_;
  FireOfferResponderParams params_;
  std::set<std::string> trees_;
  std::set<std::uint32_t> claimed_ids_;
  std::vector<Eigen::Vector3d> claimed_at_, out_at_;
  bool extinguishing_ = false;
  bool taking_off_ = false, landing_ = false;
  /// Keeps `flag` set while the robot's own `task` (TakeOff, Land) runs.
  template <class Goal, class Result>
  void watchVertical(comm::Bus& bus, const char* task, bool& flag);
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();  ///< the running FireExtinguish's fire
  std::vector<msgs::FireBid> answers_;
  std::vector<comm::Subscription> subscriptions_;
};

}  // namespace brigade::robot
