#pragma once
// What robots tell each other and the station: fires found, their own state, mission orders.

#include <cstdint>
#include <string>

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
};

enum class RobotKind : std::uint8_t { M600, M210, Siar };

struct RobotState {
  Header header;
  std::string robot;
  RobotKind kind = RobotKind::M210;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< localized, in "map"
  bool airborne = false;
  double battery_fraction = 1.0;
  double water_litres = 0;
  bool has_blanket = false;
  std::string mission;       ///< name of the running tree, empty when idle
  std::string active_task;   ///< the task node now running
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
