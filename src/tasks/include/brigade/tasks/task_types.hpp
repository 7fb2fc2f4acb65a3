#pragma once
// The goals, feedback and results of the paper's atomic tasks (Section 6), one action each on
// the robot's Bus under "<robot>/task/<name>".

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/msgs/mission.hpp"

namespace brigade::tasks {

struct TakeOffGoal {
  double height_m = 2.0;  ///< above the take-off point
};
struct TakeOffFeedback {
  double height_m = 0;
};
struct TakeOffResult {
  double height_m = 0;
  std::string message;
};

struct LandGoal {};
struct LandFeedback {
  double height_m = 0;
};
struct LandResult {
  std::string message;
};

struct GoToGoalGoal {
  Eigen::Vector3d waypoint = Eigen::Vector3d::Zero();  ///< map frame; a UGV ignores z
  std::optional<double> yaw;                           ///< heading to hold at the goal [rad]
  double tolerance_m = 0.3;
  bool hold_yaw = false;                               ///< UAVs: keep `yaw` on the way too, not only at the goal
  std::optional<double> max_speed_m_s;                 ///< UAVs: a lower horizontal speed limit
  /// UAVs: fly the straight line to the waypoint instead of planning, refused unless every point
  /// of it keeps this much clearance on the prior map [m]: a window the planner's inflation,
  /// sized for the open field, closes (a 2 m window has no free cell for a 1.2 m margin).
  std::optional<double> straight_clearance_m;
  /// A straight goal's line starts here (a window's axis), not where the UAV happens to be: it
  /// is pulled onto the line before it advances along it.
  std::optional<Eigen::Vector3d> straight_from;
};
struct GoToGoalFeedback {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double remaining_m = 0;
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();  ///< the goal gone to: the waypoint, or the free point it moved to
  bool goal_moved = false;                         ///< the waypoint was inside inflated space
};
struct GoToGoalResult {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double travelled_m = 0;
  std::string message;
};

/// An exploration path: waypoints visited in order, each reached with the local planner.
struct FollowPathGoal {
  std::vector<Eigen::Vector3d> waypoints;
  double tolerance_m = 0.5;
  /// UAVs: heading reached at the first waypoint and held from there on (a facade sweep faces
  /// the wall); none: along the path.
  std::optional<double> yaw;
  /// UAVs: horizontal speed limit after the first waypoint (slow enough for the thermal camera).
  std::optional<double> max_speed_m_s;
};
struct FollowPathFeedback {
  std::size_t next_waypoint = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};
struct FollowPathResult {
  std::size_t reached = 0;
  std::string message;
};

/// Looks for a fire with the thermal cameras and LIDAR ranging for up to `duration_s`; succeeds
/// with found = true as soon as the information filter confirms one, or with found = false when
/// the time is up.
struct FireDetection3DGoal {
  double duration_s = 60;
  msgs::FireKind kind = msgs::FireKind::Unknown;  ///< the kind to look for (Unknown: any)
  /// Only fires within `within_m` of this path count (a facade sweep looks for its facade's fire,
  /// not one on another face, or one a teammate attacks); empty: anywhere.
  std::vector<Eigen::Vector3d> near_path;
  double within_m = 4.0;
};
struct FireDetection3DFeedback {
  std::size_t candidates = 0;
};
struct FireDetection3DResult {
  bool found = false;
  msgs::FireDetection fire;
  std::string message;
};

/// The paper's four extinguishing behaviours.
enum class ExtinguishVariant : std::uint8_t { UgvWater, UavFacadeWater, UavIndoorWater, UavBlanket };
const char* toString(ExtinguishVariant v);
std::optional<ExtinguishVariant> parseExtinguishVariant(std::string_view s);

struct FireExtinguishGoal {
  ExtinguishVariant variant = ExtinguishVariant::UgvWater;
  Eigen::Vector3d fire_position = Eigen::Vector3d::Zero();
};
struct FireExtinguishFeedback {
  bool fire_in_view = false;
  double water_used_l = 0;
};
struct FireExtinguishResult {
  double water_used_l = 0;
  std::string message;
};

/// Action names on the robot's Bus.
inline std::string taskAction(const std::string& robot, const char* task) { return robot + "/task/" + task; }

}  // namespace brigade::tasks
