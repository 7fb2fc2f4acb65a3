#pragma once
// The control station (paper, Section 6.2, and beyond it): it starts the robots' missions in the
// team's order with their delays, never lets two UAVs take off at once (the take-off zone is
// locked until the UAV that has it is airborne and out of it), relays the team's state (robots'
// poses, fires reported) to every robot, and keeps airborne UAVs apart by holding the later one
// when two come closer than the minimum separation. It plans nothing and never sees the truth:
// only what the robots report on the Bus. Robots carry on without it (comm outages).
//
// Topics: in <robot>/state (RobotState), <robot>/fires (FireDetection); out team/state
// (TeamState), <robot>/hold (HoldCommand), <robot>/mission/go (MissionCommand); the action
// <robot>/mission (MissionGoal).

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
  /// The take-off zone (x, y box); empty: no zone lock beyond one take-off at a time.
  Eigen::Vector2d takeoff_min = Eigen::Vector2d::Zero(), takeoff_max = Eigen::Vector2d::Zero();
  double takeoff_clear_height_m = 2.0;  ///< a UAV this high and out of the zone frees it
  double relay_hz = 2.0;
  double supervise_hz = 5.0;
  double stale_s = 3.0;           ///< a robot's state older than this is not used
  double resend_s = 5.0;          ///< unanswered mission goals and go orders are sent again
  void visit(ParamVisitor& v);
};

struct StationLaunch {
  std::string robot;
  double time_s = 0;
};

struct StationStatistics {
  std::vector<StationLaunch> launches;
  std::uint64_t holds = 0;         ///< hold orders given
  std::size_t fires_reported = 0;  ///< distinct fire reports relayed
};

class Station {
 public:
  Station(comm::Bus& bus, std::vector<StationRobot> robots, StationParams params = {});
  ~Station();
  Station(const Station&) = delete;
  Station& operator=(const Station&) = delete;

  /// Sends every mission goal and begins the launch sequence.
  void start();
  const StationStatistics& statistics() const { return stats_; }
  /// The last state each robot reported.
  const std::map<std::string, msgs::RobotState>& robotStates() const { return states_; }
  bool launched(const std::string& robot) const;

 private:
  using MissionClient = comm::ActionClient<msgs::MissionGoal, msgs::MissionFeedback, msgs::MissionResult>;
  struct Tracked {
    StationRobot spec;
    std::unique_ptr<MissionClient> client;
    bool goal_accepted = false, goal_pending = false, launched = false, done = false;
    double launch_time_s = 0, last_send_s = -1e9;
    std::optional<std::string> held_for;  ///< held to keep clear of this UAV
  };
  void supervise();
  void relay();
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
  std::size_t next_launch_ = 0;
  double previous_launch_s_ = 0;
  bool started_ = false;
  StationStatistics stats_;
  std::vector<comm::Subscription> subscriptions_;
  std::shared_ptr<bool> alive_;
};

}  // namespace brigade::station
