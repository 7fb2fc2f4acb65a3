#pragma once
// Prints each status change as BT.CPP's StdCoutLogger does: "[time]: name  PREV -> NEW".

#include <ostream>

#include "brigade/bt/tree.hpp"

namespace brigade::bt {

class ConsoleLogger final : public StatusObserver {
 public:
  /// `skip_idle`: leave out transitions to IDLE (the resets after a completed tick).
  ConsoleLogger(Tree& tree, std::ostream& out, bool skip_idle = true);
  ~ConsoleLogger() override;
  ConsoleLogger(const ConsoleLogger&) = delete;
  ConsoleLogger& operator=(const ConsoleLogger&) = delete;
  void onStatusChange(Time when, const TreeNode& node, NodeStatus previous, NodeStatus status) override;

 private:
  Tree& tree_;
  std::ostream& out_;
  bool skip_idle_;
  Time start_;
};

}  // namespace brigade::bt
