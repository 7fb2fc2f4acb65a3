#pragma once
// The factory: node types registered with their ports, trees loaded from BehaviorTree.CPP v4
// XML (several <BehaviorTree>, <include path>, <TreeNodesModel>, SubTree remapping and
// _autoremap), trees created from them, and the model exported for Groot2.

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "brigade/bt/action_node.hpp"
#include "brigade/bt/control_node.hpp"
#include "brigade/bt/decorator_node.hpp"
#include "brigade/bt/tree.hpp"

namespace brigade::bt {

/// A tree that cannot be loaded or created; what() names the file, line and node.
class TreeError : public Error {
 public:
  using Error::Error;
};

class BehaviorTreeFactory {
 public:
  using Builder = std::function<std::unique_ptr<TreeNode>(const std::string& name, NodeConfig config)>;

  /// Registers BT.CPP's built-in nodes.
  BehaviorTreeFactory();
  ~BehaviorTreeFactory();
  BehaviorTreeFactory(const BehaviorTreeFactory&) = delete;
  BehaviorTreeFactory& operator=(const BehaviorTreeFactory&) = delete;

  void registerBuilder(NodeManifest manifest, Builder builder);
  /// T derives from a node base, has a (name, NodeConfig) constructor and, if it has ports,
  /// `static PortsList providedPorts()`.
  template <class T>
  void registerNodeType(const std::string& id, std::string description = {});
  void registerSimpleAction(const std::string& id, SimpleLeafNode::TickFunction f, PortsList ports = {});
  void registerSimpleCondition(const std::string& id, SimpleLeafNode::TickFunction f, PortsList ports = {});
  /// Registers every node of a TreeNodesModel as a stub (actions and conditions return SUCCESS,
  /// decorators pass their child's status on, controls act as a Sequence), with the model's
  /// ports; returns how many were added. Built-in nodes are never replaced; other registered
  /// nodes only with `replace` (a model to validate against, e.g. Nav2's FollowPath over ours).
  /// `source` names the file in messages.
  std::size_t registerStubsFromModel(const std::string& xml, const std::string& source = "<model>", bool replace = false);
  std::size_t registerStubsFromModelFile(const std::filesystem::path& path, bool replace = false);
  void registerScriptingEnum(const std::string& name, std::int64_t value);
  void unregister(const std::string& id);

  /// Loads the <BehaviorTree> definitions of an XML document (and what it includes). Throws
  /// TreeError. Warnings (no BTCPP_format) go to warnings().
  void registerBehaviorTreeFromFile(const std::filesystem::path& path);
  void registerBehaviorTreeFromText(const std::string& xml);
  std::vector<std::string> registeredBehaviorTrees() const;
  /// The main tree of the first document loaded: its main_tree_to_execute, or its only tree.
  std::string mainTreeId() const;
  void clearRegisteredBehaviorTrees();
  const std::vector<std::string>& warnings() const;

  /// Creates a registered tree (the main one when `tree_id` is empty). Throws TreeError.
  Tree createTree(const std::string& tree_id = {}, Blackboard::Ptr blackboard = nullptr);
  Tree createTreeFromText(const std::string& xml, Blackboard::Ptr blackboard = nullptr);
  Tree createTreeFromFile(const std::filesystem::path& path, Blackboard::Ptr blackboard = nullptr);

  const std::map<std::string, NodeManifest, std::less<>>& manifests() const;
  /// A <root BTCPP_format="4"><TreeNodesModel> with every registered node (built-ins only when
  /// asked), as Groot2 reads it.
  std::string exportModel(bool include_builtins = false) const;

 private:
  friend class TreeBuilder;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

namespace detail {
template <class T, class = void>
struct HasPorts : std::false_type {};
template <class T>
struct HasPorts<T, std::void_t<decltype(T::providedPorts())>> : std::true_type {};
template <class T>
NodeKind kindOf() {
  if constexpr (std::is_base_of_v<ConditionNode, T>) return NodeKind::Condition;
  else if constexpr (std::is_base_of_v<DecoratorNode, T>) return NodeKind::Decorator;
  else if constexpr (std::is_base_of_v<ControlNode, T>) return NodeKind::Control;
  else return NodeKind::Action;
}
}  // namespace detail

template <class T>
void BehaviorTreeFactory::registerNodeType(const std::string& id, std::string description) {
  NodeManifest m;
  m.kind = detail::kindOf<T>();
  m.id = id;
  if constexpr (detail::HasPorts<T>::value) m.ports = T::providedPorts();
  m.description = std::move(description);
  registerBuilder(std::move(m), [](const std::string& name, NodeConfig config) -> std::unique_ptr<TreeNode> {
    return std::make_unique<T>(name, std::move(config));
  });
}

}  // namespace brigade::bt
