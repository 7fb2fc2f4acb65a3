#pragma once
// The control station (paper, Section 6.2, and beyond it): it starts the robots' missions in the
// team's order with their delays, never lets two UAVs take off at once (the take-off zone is
// locked until the UAV that has it is airborne, out of it and past the hold distance from the next
// one's start), relays the team's state (robots' poses, fires reported) to every robot, and keeps
// airborne UAVs apart by holding the later one (it backs away) and braking the earlier one (it
// hovers) when two come within the minimum separation plus the hold margin. It plans nothing and never sees the truth:
// only what the robots report on the Bus. Robots carry on without it (comm outages).
//
// Re-tasking: a fire the robots report (merged across robots by distance) that none of them
// claims (msgs::FireDetection::claimed: its mission goes for it) for `unattended_after_s` is
// offered once on team/fire_offer; the robots answer on <robot>/fire_bid with their own
// planners' path costs; after `bid_window_s` the cheapest bid (ties: the robot's name) is
// awarded a MissionGoal on <robot>/mission naming the bid's tree of that robot's mission file,
// with the fire ("fire" = "x;y;z") and the bid's inputs. The robot's own mission resumes when
// the awarded tree ends. Nobody bid: offered again after `reoffer_s`. A fire reported out or
// claimed, or awarded already, is never offered.
//
// Topics: in <robot>/state (RobotState), <robot>/fires (FireDetection); out team/state
// (TeamState), <robot>/hold (HoldCommand), <robot>/mission/go (MissionCommand), team/fire_offer
// (FireOffer); in <robot>/fire_bid (FireBid); the action <robot>/mission (MissionGoal).

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/comm/action.hpp"
#include "brigade/comm/bus.hpp"
#include "brigade/core/params.hpp"
#include "brigade/msgs/mission.hpp"
#include "brigade/msgs/sensors.hpp"
#include "brigade/station/wind_mean.hpp"

namespace brigade::station {

/// One robot as the station knows it from the team file.
struct StationRobot {
  std::string name;
  bool uav = true;
  double launch_delay_s = 0.0;  ///< after the previous launch (the first: after the station starts)
  msgs::MissionGoal mission;    ///< loaded at the start; the go comes at launch
};

struct StationParams {
  double min_uav_separation_m = 3.0;
  /// A hold is released this far beyond the minimum separation (no chattering at the limit).
  double release_margin_m = 1.5;
  /// Holding starts this far beyond the minimum, so the later UAV stops before the limit.
  double hold_margin_m = 2.0;
  /// The earlier UAV of a held pair hovers while within the hold distance, and moves on this far
  /// beyond it (the later one backs off slower than the earlier one flies).
  double brake_release_margin_m = 0.5;
  bool brake_earlier_uav = true;  ///< false: only the later UAV of a pair is held (as before)
  /// A held UAV that cannot back away (a wall behind it) and the earlier one braked for it wait
  /// for each other: once the pair has not got 0.5 m farther apart in this long, they swap (the
  /// earlier one yields and backs away, the later one goes first) for at least swap_s and until
  /// they are apart. Default seeds 15 and 18: an M600 and an M210 held against the tower waited
  /// 150 s and more [s]; 0: never.
  double deadlock_s = 10.0;
  double swap_s = 30.0;
  /// Separations are judged on the closest approach within this, from the reported positions
  /// and velocities carried to now (two UAVs closing at 4 m/s need about that to stop) [s].
  double predict_s = 1.5;
  /// The take-off zone (x, y box); empty: no zone lock beyond one take-off at a time.
  Eigen::Vector2d takeoff_min = Eigen::Vector2d::Zero(), takeoff_max = Eigen::Vector2d::Zero();
  double takeoff_clear_height_m = 2.0;  ///< a UAV this high and out of the zone frees it
  double relay_hz = 2.0;
  /// The anemometer's readings are averaged over this long before they are relayed: the mean
  /// wind (what carries a falling blanket) without the gusts.
  double wind_window_s = 60.0;
  double supervise_hz = 5.0;
  double stale_s = 3.0;           ///< a robot's state older than this is not used
  double resend_s = 5.0;          ///< unanswered mission goals and go orders are sent again
  bool retask = true;             ///< offer and award the fires nobody attacks
  double fire_merge_m = 2.0;      ///< fire reports this close (any robots) are one fire
  /// Unclaimed this long before it is offered: a robot's own detection claims its fire within a
  /// tick or two of confirming it, so this only waits out the report that came first.
  double unattended_after_s = 4.0;
  double bid_window_s = 3.0;      ///< bids are taken this long after the offer
  double reoffer_s = 20.0;        ///< an offer nobody took (or an award not accepted) is made again
  double floor_height_m = 5.0;    ///< the offer's floor from the fire's height (the tower: 5 m)
  void visit(ParamVisitor& v);
};

struct StationLaunch {
  std::string robot;
  double time_s = 0;
};

/// A re-task: the fire `robot` was sent to.
struct StationAward {
  std::uint32_t offer_id = 0;
  std::string robot, reported_by, tree_id;
  msgs::FireKind kind = msgs::FireKind::Unknown;
  Eigen::Vector3d fire = Eigen::Vector3d::Zero();
  double time_s = 0, path_cost_m = 0;
  std::size_t bids = 0;   ///< bids received (refusals not counted)
  bool accepted = false;  ///< the robot's mission service took the goal
  bool failed = false;    ///< rejected, or no answer: the fire goes back to being offered
};

struct StationStatistics {
  std::vector<StationLaunch> launches;
  std::vector<StationAward> awards;
  std::uint64_t offers = 0;
  std::uint64_t holds = 0;         ///< hold orders given
  std::uint64_t swaps = 0;         ///< held pairs that waited for each other and swapped (StationParams::deadlock_s)
  std::size_t fires_reported = 0;  ///< distinct fire reports relayed
};

class Station {
 public:
  Station(comm::Bus& bus, std::vector<StationRobot> robots, StationParams params = {});
  ~Station();
  Station(const Station&) = delete;
  Station& operator=(const Station&) = delete;

  /// Whether solid structure of the prior map (a slab, a wall) lies between two points: two UAVs
  /// with it between them cannot meet there, and are not held (the M210s attacking the tower's
  /// first- and second-floor fires work 4.8 m apart, one slab between them). Without it every
  /// pair within the hold distance is held.
  using StructureBetween = std::function<bool(const Eigen::Vector3d&, const Eigen::Vector3d&)>;
  void setStructureBetween(StructureBetween between) { structure_between_ = std::move(between); }

  /// Sends every mission goal and begins the launch sequence.
  void start();
  const StationStatistics& statistics() const { return stats_; }
  /// The last state each robot reported.
  const std::map<std::string, msgs::RobotState>& robotStates() const { return states_; }
  bool launched(const std::string& robot) const;

 private:
  using MissionClient = comm::ActionClient<msgs::MissionGoal, msgs::MissionFeedback, msgs::MissionResult>;
  StructureBetween structure_between_;
  struct Incident {  ///< a fire as the reports show it, merged across robots
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    double position_trace = 1e18;  ///< of the report the position comes from (the best one)
    msgs::FireKind kind = msgs::FireKind::Unknown;
    std::string reported_by;
    enum class State { Watching, Offered, Awarded, Attended } state = State::Watching;
    bool claimed = false, out = false;
    double unclaimed_since = -1, offered_at = 0, next_offer_at = 0;
    std::uint32_t offer_id = 0;
    int offers_made = 0;  ///< re-offers are logged at debug level only
    std::map<std::string, msgs::FireBid> bids;  ///< by robot
  };
  struct Tracked {
    StationRobot spec;
    std::unique_ptr<MissionClient> client;
    bool goal_accepted = false, goal_pending = false, launched = false, done = false;
    double launch_time_s = 0, last_send_s = -1e9;
    std::optional<std::string> held_for;  ///< held to keep clear of this UAV
    std::optional<std::string> braked_for;  ///< hovering while this UAV, held for it, is close
    double waiting_since_s = -1, waiting_apart_m = 0;  ///< held with the other braked: since, how far apart then
  };
  /// Does robots_[i] yield to robots_[j] (the later one of a pair, unless a deadlock swapped them)?
  bool yieldsTo(std::size_t i, std::size_t j) const;
  /// The pair's key in swapped_: (earlier, later) by launch order.
  std::pair<std::string, std::string> swapKey(std::size_t i, std::size_t j) const;
  const Tracked* tracked(const std::string& name) const;  ///< nullptr when the team has no such robot
  Tracked* tracked(const std::string& name);
  /// Pairs (earlier, later) swapped by a deadlock, with the earliest time the swap may end [s].
  std::map<std::pair<std::string, std::string>, double> swapped_;
  void supervise();
  void relay();
  void retask();
  void award(std::size_t incident);
  void sendGoal(Tracked& t);
  void launch(Tracked& t);
  bool takeoffZoneFree(const Tracked& candidate) const;
  bool fresh(const std::string& robot) const;
  bool hasTakeoffZone() const { return (params_.takeoff_max.array() > params_.takeoff_min.array()).all(); }
  /// Over the take-off zone (false when there is none).
  bool inTakeoffZone(const Eigen::Vector3d& p) const;
  void every(double hz, void (Station::*fn)());

  comm::Bus* bus_;
  StationParams params_;
  std::vector<Tracked> robots_;  ///< in launch order
  std::map<std::string, msgs::RobotState> states_;
  std::map<std::pair<std::string, std::uint32_t>, msgs::FireDetection> fires_;
  WindMean wind_;  ///< the anemometer's readings within wind_window_s
  std::vector<Incident> incidents_;
  std::uint32_t next_offer_id_ = 0;
  std::size_t next_launch_ = 0;
  double previous_launch_s_ = 0;
  bool started_ = false;
  StationStatistics stats_;
  std::vector<comm::Subscription> subscriptions_;
  std::shared_ptr<bool> alive_;
};

}  // namespace brigade::station
