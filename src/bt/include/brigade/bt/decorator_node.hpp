#pragma once
// A node with exactly one child whose result it changes (Inverter, Retry, Timeout, ...).

#include "brigade/bt/tree_node.hpp"

namespace brigade::bt {

class DecoratorNode : public TreeNode {
 public:
  using TreeNode::TreeNode;
  NodeKind kind() const override { return NodeKind::Decorator; }
  void setChild(TreeNode* child);
  TreeNode* child() const { return children_.empty() ? nullptr : children_.front(); }

 protected:
  void halt() override { resetChild(); }
  /// Halts the child if RUNNING and sets it IDLE.
  void resetChild();
};

}  // namespace brigade::bt
