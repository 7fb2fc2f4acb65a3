#pragma once
// A node with children it ticks in its own order (Sequence, Fallback, Parallel, ...).

#include "brigade/bt/tree_node.hpp"

namespace brigade::bt {

class ControlNode : public TreeNode {
 public:
  using TreeNode::TreeNode;
  NodeKind kind() const override { return NodeKind::Control; }
  void addChild(TreeNode* child) { children_.push_back(child); }
  std::size_t childrenCount() const { return children_.size(); }

 protected:
  /// Halts the children (RUNNING ones get halt()) and sets them IDLE.
  void halt() override { resetChildren(); }
  void resetChildren();
  void haltChild(std::size_t i);
};

}  // namespace brigade::bt
