#include "brigade/bt/status.hpp"

namespace brigade::bt {

std::string_view toString(NodeStatus s) {
  switch (s) {
    case NodeStatus::Idle: return "IDLE";
    case NodeStatus::Running: return "RUNNING";
    case NodeStatus::Success: return "SUCCESS";
    case NodeStatus::Failure: return "FAILURE";
    case NodeStatus::Skipped: return "SKIPPED";
  }
  return "UNDEFINED";
}

std::optional<NodeStatus> parseNodeStatus(std::string_view s) {
  for (auto st : {NodeStatus::Idle, NodeStatus::Running, NodeStatus::Success, NodeStatus::Failure, NodeStatus::Skipped})
    if (s == toString(st)) return st;
  return std::nullopt;
}

std::string_view toString(NodeKind k) {
  switch (k) {
    case NodeKind::Action: return "Action";
    case NodeKind::Condition: return "Condition";
    case NodeKind::Control: return "Control";
    case NodeKind::Decorator: return "Decorator";
    case NodeKind::SubTree: return "SubTree";
    case NodeKind::Undefined: break;
  }
  return "Undefined";
}

std::optional<NodeKind> parseNodeKind(std::string_view s) {
  for (auto k : {NodeKind::Action, NodeKind::Condition, NodeKind::Control, NodeKind::Decorator, NodeKind::SubTree})
    if (s == toString(k)) return k;
  return std::nullopt;
}

}  // namespace brigade::bt
