#pragma once
// What robots tell each other and the station: fires found, their own state, mission orders.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "brigade/msgs/header.hpp"

namespace brigade::msgs {

enum class FireKind : std::uint8_t { Unknown, Facade, Indoor, Outdoor };

/// A fire position estimate in header.frame_id ("map"), with its covariance.
struct FireDetection {
  Header header;
  std::string robot;
  std::uint32_t fire_id = 0;  ///< the reporting robot's track id
  FireKind kind = FireKind::Unknown;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  double peak_celsius = 0;
  std::uint32_t observations = 0;
  double confidence = 0;  ///< in [0, 1]: how sure the reporting robot is that this is a fire
  /// On <robot>/fires: the reporting robot's mission goes for this fire (one of its
  /// FireDetection3D results was this track). Unclaimed fires are the ones the station re-tasks.
  bool claimed = false;
  bool out = false;  ///< the reporting robot's FireExtinguish on it succeeded
};

enum class RobotKind : std::uint8_t { M600, M210, Siar };

struct RobotState {
  Header header;
  std::string robot;
  RobotKind kind = RobotKind::M210;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< localized, in "map"
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      ///< "map" axes [m/s]
  bool airborne = false;
  /// Held for another UAV (by the station, or yielding to one on its own): without the station
  /// the UAV it yields to brakes for it, as the station would have had it.
  bool held = false;
  double battery_fraction = 1.0;
  double water_litres = 0;
  bool has_blanket = false;
  std::string mission;       ///< name of the running tree, empty when idle
  std::string active_task;   ///< the task node now running
  /// Sensors alive and localization converged: the robot may start its mission.
  bool ready = false;
  std::string not_ready_because;  ///< what readiness waits for, empty when ready
};

/// What the station relays to every robot about the team (robots' last states, fires reported).
struct TeamState {
  Header header;
  std::vector<RobotState> robots;
  std::vector<FireDetection> fires;
  /// The station anemometer's mean over its window (the gusts averaged out), map axes [m/s];
  /// `wind_samples` 0: no anemometer.
  Eigen::Vector3d wind = Eigen::Vector3d::Zero();
  int wind_samples = 0;
};

/// Re-tasking (station -> team, on "team/fire_offer"): a fire no robot's mission goes for,
/// offered once to every robot. Robots with the payload for it answer with a FireBid; the
/// cheapest bid is awarded with a MissionGoal on "<robot>/mission" naming the bid's tree.
struct FireOffer {
  Header header;
  std::uint32_t offer_id = 0;  ///< unique in the run (a re-offer of the same fire gets a new one)
  FireKind kind = FireKind::Unknown;
  int floor = 0;               ///< from the fire's height (the station's floor height)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< "map"
  std::string reported_by;     ///< the robot whose report it came from
  enum class Payload : std::uint8_t { Water, Blanket };
  Payload needs = Payload::Water;  ///< water for facade and indoor fires, a blanket for outdoor ones
};

/// A robot's answer to a FireOffer (robot -> station, on "<robot>/fire_bid"): the length of its
/// own global planner's path from where it is to its attack point for the fire, or a refusal.
struct FireBid {
  Header header;
  std::string robot;
  std::uint32_t offer_id = 0;
  bool refused = false;
  std::string refusal;   ///< why not (no payload, no tree for the kind, busy, no path, ...)
  double path_cost_m = 0;
  std::string tree_id;   ///< the tree of its mission file it would run (the award names it)
  /// Blackboard inputs the tree needs beyond "fire" (the attack point, the heading), passed
  /// back unchanged in the award: the station plans nothing.
  std::vector<std::pair<std::string, std::string>> inputs;
};

/// The station's separation order: hold (keep clear of `keep_clear_of`, hovering or backing off)
/// until released.
struct HoldCommand {
  Header header;
  std::string robot;
  bool hold = true;
  std::string keep_clear_of;  ///< the UAV it must not approach
};

/// One atomic task's life on a robot, as its task server saw it (the run's timeline).
struct TaskEvent {
  Header header;
  std::string robot;
  std::string task;  ///< take_off, land, go_to_goal, follow_path, fire_detection_3d, fire_extinguish
  enum class Kind : std::uint8_t { Started, Succeeded, Aborted, Preempted, Rejected };
  Kind kind = Kind::Started;
  std::string message;
};

/// An order from the station to one robot's mission-execution service.
struct MissionCommand {
  Header header;
  std::string robot;
  enum class Action : std::uint8_t { Load, Start, Stop };
  Action action = Action::Start;
  std::string tree_xml_path;  ///< for Load
  std::string tree_id;        ///< main tree to run; empty: the file's main_tree_to_execute
};

/// The mission-execution service of a robot, an action on "<robot>/mission": the goal loads a
/// tree and runs it, feedback reports it, cancelling stops it.
struct MissionGoal {
  std::string tree_file;  ///< BehaviorTree.CPP v4 XML (or tree_xml, when set)
  std::string tree_xml;
  std::string tree_id;    ///< empty: the file's main_tree_to_execute
  /// Entries set on the tree's root blackboard before the first tick (key, value as text),
  /// e.g. {"home", "-4;-12;4"}, {"fire", "6;-8;0"}: the team file's points, a re-tasked fire.
  std::vector<std::pair<std::string, std::string>> inputs;
};
struct MissionFeedback {
  std::string tree_id;
  std::string running_node;  ///< the deepest RUNNING node
  std::uint64_t ticks = 0;
};
struct MissionResult {
  std::string status;  ///< "SUCCESS", "FAILURE" or "HALTED"
  std::string message;
};

}  // namespace brigade::msgs
