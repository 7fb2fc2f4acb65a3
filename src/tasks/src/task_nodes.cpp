#include "brigade/tasks/task_nodes.hpp"

#include <cmath>

#include <fmt/format.h>

namespace brigade::bt {

tasks::Waypoints TypeTraits<tasks::Waypoints>::fromString(std::string_view s) {
  tasks::Waypoints out;
  std::string_view rest = s;
  while (!rest.empty()) {
    const auto bar = rest.find('|');
    std::string_view part = rest.substr(0, bar);
    while (!part.empty() && part.front() == ' ') part.remove_prefix(1);
    while (!part.empty() && part.back() == ' ') part.remove_suffix(1);
    if (!part.empty()) out.push_back(detail::vector3FromString(part));
    if (bar == std::string_view::npos) break;
    rest.remove_prefix(bar + 1);
  }
  if (out.empty()) throw ConversionError(fmt::format("'{}' has no waypoints: expected \"x,y,z | x,y,z | ...\"", s));
  return out;
}

}  // namespace brigade::bt

namespace brigade::tasks {

using bt::InputPort;
using bt::NodeStatus;
using bt::OutputPort;
using bt::PortsList;
using bt::TreeNode;

const char* toString(ExtinguishVariant v) {
  switch (v) {
    case ExtinguishVariant::UgvWater: return "ugv_water";
    case ExtinguishVariant::UavFacadeWater: return "uav_facade_water";
    case ExtinguishVariant::UavIndoorWater: return "uav_indoor_water";
    case ExtinguishVariant::UavBlanket: return "uav_blanket";
  }
  return "?";
}

std::optional<ExtinguishVariant> parseExtinguishVariant(std::string_view s) {
  for (auto v : {ExtinguishVariant::UgvWater, ExtinguishVariant::UavFacadeWater, ExtinguishVariant::UavIndoorWater, ExtinguishVariant::UavBlanket})
    if (s == toString(v)) return v;
  return std::nullopt;
}

RobotTaskClients::RobotTaskClients(comm::Bus& bus, std::string robot)
    : take_off(bus, taskAction(robot, "take_off")),
      land(bus, taskAction(robot, "land")),
      go_to_goal(bus, taskAction(robot, "go_to_goal")),
      follow_path(bus, taskAction(robot, "follow_path")),
      fire_detection(bus, taskAction(robot, "fire_detection_3d")),
      fire_extinguish(bus, taskAction(robot, "fire_extinguish")),
      bus_(&bus),
      robot_(std::move(robot)) {
  go_sub_ = bus.subscribe<msgs::MissionCommand>(robot_ + "/mission/go", [this](const msgs::MissionCommand& c) {
    if (c.action == msgs::MissionCommand::Action::Start) started_ = true;
  });
}

namespace {

/// A BT action that runs one task through its action client.
template <class Goal, class Feedback, class Result>
class TaskNode : public bt::StatefulActionNode {
 public:
  using Client = comm::ActionClient<Goal, Feedback, Result>;
  struct Binding {
    Client* client = nullptr;  ///< null: validation only
    std::function<Goal(TreeNode&)> goal;
    std::function<void(TreeNode&, const Result&)> result;  ///< writes output ports on success
  };
  TaskNode(const std::string& name, bt::NodeConfig config, Binding binding) : StatefulActionNode(name, std::move(config)), b_(std::move(binding)) {}

  NodeStatus onStart() override {
    if (!b_.client) throw Error(fmt::format("node [{}] ({}): no robot is connected to run this task (a validation-only factory)", name(), registrationId()));
    Goal goal;
    try {
      goal = b_.goal(*this);
    } catch (const Error& e) {
      throw Error(fmt::format("node [{}] ({}): {}", name(), registrationId(), e.what()));
    }
    final_ = std::make_shared<std::optional<std::pair<comm::GoalState, std::optional<Result>>>>();
    auto slot = final_;
    typename Client::Callbacks cb;
    cb.on_result = [slot](comm::GoalState s, const std::optional<Result>& r) { *slot = std::make_pair(s, r); };
    id_ = b_.client->sendGoal(goal, std::move(cb));
    return check();
  }
  NodeStatus onRunning() override { return check(); }
  void onHalted() override {
    if (b_.client && final_ && !final_->has_value()) b_.client->cancel(id_);
    final_.reset();
  }

 private:
  NodeStatus check() {
    if (!final_ || !final_->has_value()) return NodeStatus::Running;
    const auto [state, result] = **final_;
    final_.reset();
    if (state == comm::GoalState::Succeeded) {
      if (result && b_.result) b_.result(*this, *result);
      return NodeStatus::Success;
    }
    return NodeStatus::Failure;
  }
  Binding b_;
  comm::GoalId id_ = 0;
  std::shared_ptr<std::optional<std::pair<comm::GoalState, std::optional<Result>>>> final_;
};

template <class G, class F, class R>
void addTask(bt::BehaviorTreeFactory& f, const std::string& id, PortsList ports, std::string description, typename TaskNode<G, F, R>::Binding binding) {
  bt::NodeManifest m;
  m.kind = bt::NodeKind::Action;
  m.id = id;
  m.ports = std::move(ports);
  m.description = std::move(description);
  f.registerBuilder(std::move(m), [binding](const std::string& name, bt::NodeConfig c) { return std::make_unique<TaskNode<G, F, R>>(name, std::move(c), binding); });
}

/// MathOperation on numbers and positions: + and - between two numbers or two positions,
/// * and / of a position (or number) by a number.
bt::Value mathOperation(const bt::Value& a, const bt::Value& b, const std::string& op) {
  auto position = [](const bt::Value& v) -> std::optional<Eigen::Vector3d> {
    if (v.kind() == bt::Value::Kind::Other)
      if (const auto* p = std::any_cast<Eigen::Vector3d>(&v.asObject())) return *p;
    if (v.kind() == bt::Value::Kind::String && (v.asString().find(';') != std::string::npos || v.asString().find(',') != std::string::npos))
      return bt::detail::vector3FromString(v.asString());
    return std::nullopt;
  };
  auto number = [](const bt::Value& v) -> std::optional<double> {
    if (v.isNumber()) return v.toReal();
    if (v.kind() == bt::Value::Kind::String) {
      try {
        return bt::detail::parseReal(v.asString());
      } catch (const bt::ConversionError&) {
      }
    }
    return std::nullopt;
  };
  const auto pa = position(a), pb = position(b);
  const auto na = number(a), nb = number(b);
  if (op != "+" && op != "-" && op != "*" && op != "/") throw Error(fmt::format("MathOperation: operator '{}' is not one of + - * /", op));
  if (pa && pb && (op == "+" || op == "-")) {
    const Eigen::Vector3d r = op == "+" ? Eigen::Vector3d(*pa + *pb) : Eigen::Vector3d(*pa - *pb);
    return bt::Value::object(std::any(r));
  }
  if (pa && nb && (op == "*" || op == "/")) {
    const Eigen::Vector3d r = op == "*" ? Eigen::Vector3d(*pa * *nb) : Eigen::Vector3d(*pa / *nb);
    return bt::Value::object(std::any(r));
  }
  if (na && nb) {
    const double r = op == "+" ? *na + *nb : op == "-" ? *na - *nb : op == "*" ? *na * *nb : *na / *nb;
    return bt::Value(r);
  }
  throw Error(fmt::format("MathOperation: cannot compute {} {} {} (numbers and positions \"x;y;z\" only)", a.describe(), op, b.describe()));
}

class MathOperationNode : public bt::SyncActionNode {
 public:
  using SyncActionNode::SyncActionNode;
  static PortsList providedPorts() {
    return {bt::required(InputPort("a", "a number or a position")), bt::required(InputPort("b", "a number or a position")),
            InputPort<std::string>("operator", "+", "+ or - (numbers, positions), * or / (by a number)"),
            bt::required(OutputPort("result", "where the result goes"))};
  }

 protected:
  NodeStatus tick() override {
    const bt::Value r = mathOperation(getInput<bt::Value>("a").value(), getInput<bt::Value>("b").value(), getInput<std::string>("operator").value());
    auto written = setOutput("result", r);
    if (!written) throw Error(written.error());
    return NodeStatus::Success;
  }
};

class CheckBoolNode : public bt::ConditionNode {
 public:
  using ConditionNode::ConditionNode;
  static PortsList providedPorts() { return {bt::required(InputPort<bool>("value", "SUCCESS when true"))}; }

 protected:
  NodeStatus tick() override {
    auto v = getInput<bool>("value");
    return v && *v ? NodeStatus::Success : NodeStatus::Failure;
  }
};

class WaitNode : public bt::StatefulActionNode {
 public:
  using StatefulActionNode::StatefulActionNode;
  static PortsList providedPorts() { return {bt::required(InputPort<double>("seconds", "how long to wait, in tree time"))}; }
  NodeStatus onStart() override {
    const double s = getInput<double>("seconds").value();
    if (!(s >= 0)) throw Error(fmt::format("node [{}]: Wait seconds={} must not be negative", name(), s));
    until_ = now() + secondsToDuration(s);
    return now() >= until_ ? NodeStatus::Success : NodeStatus::Running;
  }
  NodeStatus onRunning() override { return now() >= until_ ? NodeStatus::Success : NodeStatus::Running; }
  void onHalted() override {}

 private:
  Time until_;
};

/// RUNNING until the station's go arrives, then SUCCESS (a condition that waits, so the robot's
/// tree can sit at the start of its mission while the station orders take-offs).
class WaitForStartNode : public bt::ConditionNode {
 public:
  WaitForStartNode(const std::string& name, bt::NodeConfig config, RobotTaskClients* clients) : ConditionNode(name, std::move(config)), clients_(clients) {}

 protected:
  NodeStatus tick() override {
    if (!clients_) throw Error(fmt::format("node [{}] (WaitForStart): no robot is connected (a validation-only factory)", name()));
    return clients_->started() ? NodeStatus::Success : NodeStatus::Running;
  }

 private:
  RobotTaskClients* clients_;
};

}  // namespace

void registerMissionNodes(bt::BehaviorTreeFactory& f, RobotTaskClients* c) {
  using bt::required;
  // GoToGoal and FlyThrough share the go_to_goal action and its result.
  const auto outputPosition = [](TreeNode& n, const GoToGoalResult& r) {
    if (n.binding("position")) n.setOutput("position", r.position);
  };
  addTask<TakeOffGoal, TakeOffFeedback, TakeOffResult>(
      f, "TakeOff", {InputPort<double>("height", "2.0", "height above the take-off point [m]")}, "Take off and climb (UAVs); CANCELED when not ready",
      {c ? &c->take_off : nullptr, [](TreeNode& n) { return TakeOffGoal{n.getInput<double>("height").value()}; }, {}});
  addTask<LandGoal, LandFeedback, LandResult>(f, "Land", {}, "Land where the UAV is", {c ? &c->land : nullptr, [](TreeNode&) { return LandGoal{}; }, {}});
  addTask<GoToGoalGoal, GoToGoalFeedback, GoToGoalResult>(
      f, "GoToGoal",
      {required(InputPort<Eigen::Vector3d>("waypoint", "the goal in the map frame, \"x;y;z\"")), InputPort<double>("yaw", "heading to hold at the goal [rad]"),
       InputPort<double>("tolerance", "0.3", "distance at which the goal is reached [m]"), OutputPort<Eigen::Vector3d>("position", "where the robot ended")},
      "Plan (global, then local at every scan) and go to a waypoint; CANCELED when there is no path",
      {c ? &c->go_to_goal : nullptr,
       [](TreeNode& n) {
         GoToGoalGoal g;
         g.waypoint = n.getInput<Eigen::Vector3d>("waypoint").value();
         if (auto y = n.getInput<double>("yaw")) g.yaw = *y;
         g.tolerance_m = n.getInput<double>("tolerance").value();
         return g;
       },
       outputPosition});
  addTask<GoToGoalGoal, GoToGoalFeedback, GoToGoalResult>(
      f, "FlyThrough",
      {required(InputPort<Eigen::Vector3d>("waypoint", "the goal in the map frame, \"x;y;z\"")),
       InputPort<double>("yaw", "heading to hold all along [rad] (default: along the line)"), InputPort<double>("speed", "0.5", "horizontal speed limit [m/s]"),
       InputPort<double>("clearance", "0.8", "least distance from the prior map's obstacles along the line [m]"),
       InputPort<Eigen::Vector3d>("from", "the line's start, \"x;y;z\" (default: where the UAV is); it is pulled onto the line first"),
       InputPort<double>("tolerance", "0.3", "distance at which the goal is reached [m]"), OutputPort<Eigen::Vector3d>("position", "where the robot ended")},
      "UAVs: fly the straight line to a waypoint, neither planned nor re-planned (a window the planner's inflation closes); CANCELED when the line "
      "passes closer than the clearance to the prior map's obstacles",
      {c ? &c->go_to_goal : nullptr,
       [](TreeNode& n) {
         GoToGoalGoal g;
         g.waypoint = n.getInput<Eigen::Vector3d>("waypoint").value();
         if (auto y = n.getInput<double>("yaw")) g.yaw = *y;
         g.hold_yaw = g.yaw.has_value();
         g.max_speed_m_s = n.getInput<double>("speed").value();
         g.straight_clearance_m = n.getInput<double>("clearance").value();
         if (auto from = n.getInput<Eigen::Vector3d>("from")) g.straight_from = *from;
         g.tolerance_m = n.getInput<double>("tolerance").value();
         return g;
       },
       outputPosition});
  addTask<FollowPathGoal, FollowPathFeedback, FollowPathResult>(
      f, "FollowPath",
      {required(InputPort<Waypoints>("waypoints", "exploration path, \"x,y,z | x,y,z | ...\"")), InputPort<double>("tolerance", "0.5", "waypoint tolerance [m]"),
       InputPort<double>("yaw", "UAVs: heading to hold all along [rad] (default: along the path)"),
       InputPort<double>("speed", "UAVs: horizontal speed limit [m/s] (default: the tracker's)")},
      "Visit the waypoints of an exploration path in order",
      {c ? &c->follow_path : nullptr,
       [](TreeNode& n) {
         FollowPathGoal g{n.getInput<Waypoints>("waypoints").value(), n.getInput<double>("tolerance").value(), std::nullopt, std::nullopt};
         if (auto y = n.getInput<double>("yaw")) g.yaw = *y;
         if (auto v = n.getInput<double>("speed")) g.max_speed_m_s = *v;
         return g;
       },
       {}});
  addTask<FireDetection3DGoal, FireDetection3DFeedback, FireDetection3DResult>(
      f, "FireDetection3D",
      {InputPort<double>("duration", "60", "how long to look [s]"), InputPort<std::string>("kind", "any", "facade, indoor, outdoor or any"),
       InputPort<Waypoints>("near", "only fires near this path count, \"x,y,z | x,y,z | ...\" (default: anywhere)"),
       InputPort<double>("within", "4.0", "how near to the path [m]"),
       OutputPort<bool>("found", "whether a fire was confirmed"), OutputPort<Eigen::Vector3d>("fire_position", "the fire in the map frame")},
      "Detect a fire with the thermal cameras and LIDAR ranging; succeeds when one is confirmed or the time is up",
      {c ? &c->fire_detection : nullptr,
       [](TreeNode& n) {
         FireDetection3DGoal g;
         g.duration_s = n.getInput<double>("duration").value();
         const std::string k = n.getInput<std::string>("kind").value();
         g.kind = k == "facade" ? msgs::FireKind::Facade : k == "indoor" ? msgs::FireKind::Indoor : k == "outdoor" ? msgs::FireKind::Outdoor : msgs::FireKind::Unknown;
         if (k != "facade" && k != "indoor" && k != "outdoor" && k != "any") throw Error(fmt::format("kind='{}' is not facade, indoor, outdoor or any", k));
         if (auto p = n.getInput<Waypoints>("near")) g.near_path = *p;
         g.within_m = n.getInput<double>("within").value();
         return g;
       },
       [](TreeNode& n, const FireDetection3DResult& r) {
         if (n.binding("found")) n.setOutput("found", r.found);
         if (r.found && n.binding("fire_position")) n.setOutput("fire_position", r.fire.position);
       }});
  addTask<FireExtinguishGoal, FireExtinguishFeedback, FireExtinguishResult>(
      f, "FireExtinguish",
      {required(InputPort<std::string>("variant", "ugv_water, uav_facade_water, uav_indoor_water or uav_blanket")),
       required(InputPort<Eigen::Vector3d>("fire_position", "the fire to put out, map frame"))},
      "Put out a fire by visual servoing: water from the UGV or a UAV (facade, indoor) or a blanket",
      {c ? &c->fire_extinguish : nullptr,
       [](TreeNode& n) {
         FireExtinguishGoal g;
         const std::string v = n.getInput<std::string>("variant").value();
         const auto parsed = parseExtinguishVariant(v);
         if (!parsed) throw Error(fmt::format("variant='{}' is not ugv_water, uav_facade_water, uav_indoor_water or uav_blanket", v));
         g.variant = *parsed;
         g.fire_position = n.getInput<Eigen::Vector3d>("fire_position").value();
         return g;
       },
       {}});
  f.registerNodeType<MathOperationNode>("MathOperation", "a + b, a - b, a * b, a / b on numbers and positions");
  f.registerNodeType<CheckBoolNode>("CheckBool", "SUCCESS when the value is true");
  f.registerNodeType<WaitNode>("Wait", "RUNNING for a number of seconds of tree time");
  bt::NodeManifest start{bt::NodeKind::Condition, "WaitForStart", {}, "RUNNING until the station's go, then SUCCESS", false};
  f.registerBuilder(start, [c](const std::string& name, bt::NodeConfig config) { return std::make_unique<WaitForStartNode>(name, std::move(config), c); });
}

}  // namespace brigade::tasks
