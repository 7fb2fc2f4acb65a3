#pragma once
// The status a node returns from a tick, with BehaviorTree.CPP's names and numbering (the .btlog
// and Groot2 formats carry these numbers).

#include <cstdint>
#include <optional>
#include <string_view>

namespace brigade::bt {

enum class NodeStatus : std::uint8_t { Idle = 0, Running = 1, Success = 2, Failure = 3, Skipped = 4 };

/// "IDLE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED".
std::string_view toString(NodeStatus s);
/// Parses the names above (as ports such as Precondition's `else` take them).
std::optional<NodeStatus> parseNodeStatus(std::string_view s);

constexpr bool isCompleted(NodeStatus s) { return s == NodeStatus::Success || s == NodeStatus::Failure; }
constexpr bool isActive(NodeStatus s) { return s != NodeStatus::Idle && s != NodeStatus::Skipped; }

/// The five kinds of node BT.CPP's XML and TreeNodesModel know.
enum class NodeKind : std::uint8_t { Undefined = 0, Action = 1, Condition = 2, Control = 3, Decorator = 4, SubTree = 5 };

/// "Action", "Condition", "Control", "Decorator", "SubTree" (the model's tag names).
std::string_view toString(NodeKind k);
std::optional<NodeKind> parseNodeKind(std::string_view s);

}  // namespace brigade::bt
