#pragma once
// A created tree: it owns its nodes, subtree blackboards and the context they share, and is
// ticked from one thread.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "brigade/bt/tree_node.hpp"

namespace brigade::bt {

class Tree {
 public:
  struct Subtree {
    std::string instance_name;  ///< "" for the main tree, else the path of SubTree instances
    std::string tree_id;
    Blackboard::Ptr blackboard;
    std::vector<TreeNode*> nodes;  ///< in creation (uid) order
  };

  Tree();
  Tree(Tree&&) noexcept;
  Tree& operator=(Tree&&) noexcept;
  ~Tree();

  TreeNode* rootNode() const { return nodes_.empty() ? nullptr : nodes_.front().get(); }
  /// Every node in creation order; uid i is node i - 1.
  const std::vector<std::unique_ptr<TreeNode>>& nodes() const { return nodes_; }
  const std::vector<Subtree>& subtrees() const { return subtrees_; }
  Blackboard::Ptr rootBlackboard() const { return subtrees_.empty() ? nullptr : subtrees_.front().blackboard; }
  TreeNode* nodeByUid(std::uint16_t uid) const { return uid >= 1 && uid <= nodes_.size() ? nodes_[uid - 1u].get() : nullptr; }

  /// Re-ticks one tickOnce() may make on wake-ups (BT.CPP has no bound). A legitimate chain
  /// makes one per child that completed at once (a Repeat of 200,000 synchronous cycles makes
  /// 199,999, which completes); reaching it means the tree never completes in this tick (a
  /// Repeat or Retry without end over synchronous children, asynchronous children restarting
  /// each other), which BT.CPP spins on forever. A million re-ticks of a small tree take about
  /// 0.05-0.1 s here, the time such a tree stalls before the error.
  static constexpr std::size_t kMaxWakeUpTicks = 1000000;

  /// One tick of the root, then again at once while a node asked to be woken up and the root
  /// is RUNNING (BT.CPP's tickOnce). A completed root is reset to IDLE. After kMaxWakeUpTicks
  /// re-ticks the tree is halted and an Error names the nodes that were running.
  NodeStatus tickOnce();
  /// Exactly one tick, whatever wake-ups were asked for.
  NodeStatus tickExactlyOnce();
  /// Ticks until the root completes, calling `wait` between RUNNING ticks (it should let time
  /// pass: sleep, or advance a simulated clock).
  NodeStatus tickWhileRunning(const std::function<void()>& wait);
  /// Halts every running node.
  void haltTree();

  /// Tree time comes from `clock` (null: steady wall time). The tree keeps the pointer.
  void setClock(const Clock* clock) { context_->clock = clock; }
  const Clock* clock() const { return context_->clock; }
  void addObserver(StatusObserver* o);
  void removeObserver(StatusObserver* o);
  TreeContext& context() { return *context_; }

  /// The XML of the tree as created (every node with its `_uid`), as BT.CPP's
  /// WriteTreeToXML(tree, add_metadata, add_builtin_models) writes it for Groot2.
  std::string toXml(bool add_metadata = true, bool add_builtin_models = false) const;

 private:
  friend class TreeBuilder;
  NodeStatus tickRoot(bool exactly_once);
  Error reTickLimitReached();
  std::unique_ptr<TreeContext> context_;
  std::vector<std::unique_ptr<TreeNode>> nodes_;
  std::vector<Subtree> subtrees_;
  std::vector<std::shared_ptr<const void>> keep_alive_;  ///< manifests and enums the nodes point to
};

}  // namespace brigade::bt
