#include "brigade/bt/console_logger.hpp"

#include <fmt/format.h>

namespace brigade::bt {

ConsoleLogger::ConsoleLogger(Tree& tree, std::ostream& out, bool skip_idle) : tree_(tree), out_(out), skip_idle_(skip_idle), start_(tree.context().now()) {
  tree_.addObserver(this);
}
ConsoleLogger::~ConsoleLogger() { tree_.removeObserver(this); }

void ConsoleLogger::onStatusChange(Time when, const TreeNode& node, NodeStatus previous, NodeStatus status) {
  if (skip_idle_ && status == NodeStatus::Idle) return;
  out_ << fmt::format("[{:.3f}]: {:<25} {} -> {}\n", toSeconds(when - start_), node.name(), toString(previous), toString(status));
}

}  // namespace brigade::bt
