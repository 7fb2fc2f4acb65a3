#pragma once
// Leaves: synchronous actions and conditions, and asynchronous (stateful) actions that stay
// RUNNING across ticks and are halted when a reactive parent preempts them.

#include <functional>

#include "brigade/bt/tree_node.hpp"

namespace brigade::bt {

/// An action that completes within its tick (must not return RUNNING).
class SyncActionNode : public TreeNode {
 public:
  using TreeNode::TreeNode;
  NodeKind kind() const override { return NodeKind::Action; }
};

/// A condition: SUCCESS or FAILURE, never RUNNING.
class ConditionNode : public TreeNode {
 public:
  using TreeNode::TreeNode;
  NodeKind kind() const override { return NodeKind::Condition; }
};

/// BT.CPP's StatefulActionNode: onStart() on the first tick, onRunning() while RUNNING,
/// onHalted() when halted while RUNNING.
class StatefulActionNode : public TreeNode {
 public:
  using TreeNode::TreeNode;
  NodeKind kind() const override { return NodeKind::Action; }

  virtual NodeStatus onStart() = 0;
  virtual NodeStatus onRunning() = 0;
  virtual void onHalted() = 0;

 protected:
  NodeStatus tick() final;
  void halt() final;
};

/// A leaf from a function (BT.CPP's registerSimpleAction / registerSimpleCondition).
class SimpleLeafNode : public TreeNode {
 public:
  using TickFunction = std::function<NodeStatus(TreeNode&)>;
  SimpleLeafNode(std::string name, NodeConfig config, NodeKind kind, TickFunction f)
      : TreeNode(std::move(name), std::move(config)), kind_(kind), f_(std::move(f)) {}
  NodeKind kind() const override { return kind_; }

 protected:
  NodeStatus tick() override { return f_(*this); }

 private:
  NodeKind kind_;
  TickFunction f_;
};

}  // namespace brigade::bt
