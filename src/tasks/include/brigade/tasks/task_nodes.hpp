#pragma once
// The mission nodes: BT actions that send a task's goal to the robot's action server and map
// its final state (SUCCEEDED -> SUCCESS; CANCELED, ABORTED, PREEMPTED, lost -> FAILURE; halting
// the node preempts the goal), and the logic nodes of the paper's missions (CheckBool,
// MathOperation, Wait, WaitForStart).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "brigade/bt/factory.hpp"
#include "brigade/comm/action.hpp"
#include "brigade/tasks/task_types.hpp"

namespace brigade::tasks {

/// Waypoints written in XML as "x,y,z | x,y,z | ...".
using Waypoints = std::vector<Eigen::Vector3d>;

/// One robot's connection to its task servers, shared by the nodes of its trees.
class RobotTaskClients {
 public:
  RobotTaskClients(comm::Bus& bus, std::string robot);
  comm::Bus& bus() { return *bus_; }
  const std::string& robot() const { return robot_; }
  /// True once the station's go for this robot has arrived (topic "<robot>/mission/go") and
  /// the robot is ready (the readiness check, when one is set: sensors alive, localized).
  bool started() const { return started_ && (!ready_ || ready_()); }
  void setReadinessCheck(std::function<bool()> ready) { ready_ = std::move(ready); }

  comm::ActionClient<TakeOffGoal, TakeOffFeedback, TakeOffResult> take_off;
  comm::ActionClient<LandGoal, LandFeedback, LandResult> land;
  comm::ActionClient<GoToGoalGoal, GoToGoalFeedback, GoToGoalResult> go_to_goal;
  comm::ActionClient<FollowPathGoal, FollowPathFeedback, FollowPathResult> follow_path;
  comm::ActionClient<FireDetection3DGoal, FireDetection3DFeedback, FireDetection3DResult> fire_detection;
  comm::ActionClient<FireExtinguishGoal, FireExtinguishFeedback, FireExtinguishResult> fire_extinguish;

 private:
  comm::Bus* bus_;
  std::string robot_;
  bool started_ = false;
  std::function<bool()> ready_;
  comm::Subscription go_sub_;
};

/// Registers the mission nodes. With `clients` null the nodes are known (for validation and
/// the model Groot2 reads) but the task nodes fail when ticked.
void registerMissionNodes(bt::BehaviorTreeFactory& factory, RobotTaskClients* clients);

}  // namespace brigade::tasks

namespace brigade::bt {
template <>
struct TypeTraits<tasks::Waypoints> {
  static std::string name() { return "Waypoints"; }
  static tasks::Waypoints fromString(std::string_view s);
};
}  // namespace brigade::bt
