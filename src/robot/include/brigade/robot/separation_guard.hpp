#pragma once
// Keeps a UAV clear of the others, on board: between the tasks' velocity commands and the
// autopilot. With the station's hold order (<robot>/hold) it backs away from the UAV it must
// keep clear of (positions from the relayed team/state); when the team state is stale (a comm
// outage) it keeps to its own sector and altitude band from the team file, so UAVs stay apart
// without the station. Held, it backs away only into free space of the prior map (a UAV held
// behind a window backed into the wall) and otherwise holds where the hold found it: a zero
// velocity lets a gust carry it off. A hold that finds it inside the prior map's inflation (in a
// window) waits until it is out (FlyThrough backs out meanwhile).

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "brigade/comm/bus.hpp"
#include "brigade/control/pi_servo.hpp"
#include "brigade/core/angles.hpp"
#include "brigade/map/nav_grid.hpp"
#include "brigade/msgs/msgs.hpp"
#include "brigade/robot/team_config.hpp"

namespace brigade::robot {

struct SeparationGuardParams {
  double stale_s = 5.0;             ///< team state older than this: fall back to the sector
  double back_off_speed_m_s = 0.8;  ///< while held, away from the other UAV
  double clear_distance_m = 6.0;    ///< held and farther than this from it: hover
  double return_speed_m_s = 0.5;    ///< outside its sector or band: back in at this speed
  double back_off_check_m = 1.5;    ///< backs away only when the point this far along is free
  /// Held and not backing away, it holds the hold point with a damped PI servo (a P pull of
  /// 1 1/s up to 0.8 m/s let a gust carry an M210 held by a window 0.7 m back into its frame,
  /// default seed 11).
  double hold_gain_1_s = 2.5;       ///< speed per metre off the hold point [1/s]
  double hold_integral_1_s = 0.5;   ///< integral over proportional gain [1/s]
  double hold_damping = 1.0;        ///< speed taken off per m/s of drift (when the velocity is known)
  double hold_speed_m_s = 1.5;      ///< the hold's speed limit [m/s]
  /// A hold starts once the UAV is this far beyond the map's inflation (from obstacle cell
  /// centres) as well as out of it: held 1.0 m off the tower's south wall just out of its window,
  /// an M210 sat there 80 s in the gusts and met the wall (default seeds 11 and 12) [m].
  double hold_margin_m = 0.6;
  /// Without the team's news (the station silent) a UAV still hears the UAVs launched before it
  /// (watchPeers) and yields to them as the station would have: held while one is, or within
  /// peer_predict_s would be, nearer than this, until it is peer_release_distance_m off. The bands
  /// alone let default seed 20's M600 (at 4.8 m, band [2, 5]) and floor-1 M210 (7.0 m, band
  /// [5.5, 9]) come within 2.2 m in the station's outage.
  /// Held by a peer it backs away until the release distance (not only clear_distance_m).
  double peer_hold_distance_m = 5.0;
  double peer_release_distance_m = 6.5;
  double peer_predict_s = 1.5;
  /// The peers are heard from once the team state is this old (the station relays at 2 Hz): in
  /// the stale_s before the sector and band take over, nobody held default seed 20's pair [s].
  double peer_after_s = 0.6;
  /// Without the station, a later UAV held for this one and nearer than this (now or within
  /// peer_predict_s) has it brake, as the station's brake_earlier_uav does, until it is this plus
  /// 0.5 m off: the station's brake lapsed with its word, and default seed 15's M600 flew on at
  /// the floor-1 M210 it had braked for, held against the tower (2.0 m) [m].
  double peer_brake_distance_m = 5.0;
};

class SeparationGuard {
 public:
  /// `navigation` (the planner's grid, inflated by the robot's margin; may be null) tells where
  /// backing away is safe; it must outlive the guard.
  SeparationGuard(comm::Bus& bus, std::string robot, GroundBox sector, std::vector<double> altitude_band,
                  const map::NavGrid* navigation = nullptr, SeparationGuardParams params = {});
  /// The command the autopilot gets for `command` at pose `me` (map frame; `velocity` damps the
  /// hold when known), in the same frame.
  msgs::VelocityCommand filter(const msgs::VelocityCommand& command, const Pose3& me,
                               const std::optional<Eigen::Vector3d>& velocity = std::nullopt) const;
  /// Listen to the other robots directly (`<name>/state`): without the station it yields to those
  /// launched before it, and brakes (hovers) for a later one that reports itself held nearby.
  void watchPeers(const std::vector<std::string>& earlier, const std::vector<std::string>& later = {});
  /// Held now: by the station (its word fresh), or yielding to a peer without it (as of the last
  /// filter()). The tasks see this as PlatformState::held (FlyThrough backs out, GoToGoal waits).
  bool held() const { return (stationHold() && !teamStale()) || peer_hold_ || peer_brake_; }
  /// The last filter() flew the hold's own command (a hold begun, not one waiting beside structure).
  bool overriding() const { return hold_point_.has_value(); }
  bool teamStale() const;
  /// The team state is older than peer_after_s (or there is none).
  bool teamLate() const;
  /// `p` is in an inflated obstacle cell of the navigation grid (false without one).
  bool blockedAt(const Eigen::Vector3d& p) const;
  /// Inside the inflation, or within hold_margin_m of it.
  bool besideStructure(const Eigen::Vector3d& p) const;
  /// An obstacle cell of the navigation grid on the segment from `a` to `b` (a slab between two
  /// floors): the station does not hold such a pair, nor does the guard without it.
  bool structureBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  /// No inflated obstacle within back_off_check_m of `p` along `direction`.
  bool freeAlong(const Eigen::Vector3d& p, const Eigen::Vector3d& direction) const;
  /// Commands changed so far (held or kept in the sector).
  std::uint64_t interventions() const { return interventions_; }

 private:
  comm::Bus* bus_;
  std::string robot_;
  GroundBox sector_;
  std::vector<double> band_;
  const map::NavGrid* navigation_;
  SeparationGuardParams params_;
  mutable std::optional<Eigen::Vector3d> hold_point_;  ///< where the current hold keeps it
  mutable control::PiServo hold_servo_;
  mutable Time last_hold_step_;
  std::optional<msgs::HoldCommand> hold_;
  std::optional<msgs::TeamState> team_;
  std::map<std::string, msgs::RobotState> earlier_;  ///< the earlier robots, as they report themselves
  std::map<std::string, msgs::RobotState> later_;  ///< the later robots, as they report themselves
  mutable bool peer_hold_ = false;
  mutable bool peer_brake_ = false;
  bool stationHold() const { return hold_ && hold_->hold; }
  /// A robot as it reports itself (without the station's word).
  struct Peer {
    Eigen::Vector3d position, velocity;  ///< carried to now from its report
  };
  /// Airborne, reported within stale_s; of the later robots only those held.
  std::vector<Peer> freshPeers(const std::map<std::string, msgs::RobotState>& reports, bool held_only = false) const;
  /// Those of `peers` with no structure between them and `p`.
  std::vector<Peer> inTheOpen(std::vector<Peer> peers, const Eigen::Vector3d& p) const;
  /// The nearest of `peers` nearer than `within` now or within peer_predict_s (closing at `velocity`).
  std::optional<Eigen::Vector3d> closestApproach(const std::vector<Peer>& peers, const Eigen::Vector3d& p,
                                                 const std::optional<Eigen::Vector3d>& velocity, double within) const;
  std::optional<Eigen::Vector3d> nearestPeer(const Eigen::Vector3d& p) const;
  /// An earlier peer nearer than the hold distance now or within peer_predict_s.
  std::optional<Eigen::Vector3d> peerTooClose(const Eigen::Vector3d& p, const std::optional<Eigen::Vector3d>& velocity) const;
  mutable std::uint64_t interventions_ = 0;
  std::vector<comm::Subscription> subscriptions_;
};

}  // namespace brigade::robot
