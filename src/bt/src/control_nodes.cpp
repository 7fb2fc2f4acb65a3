// The control nodes, with BT.CPP 4.10's semantics, halting included.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "brigade/bt/factory.hpp"
#include "builtin_nodes.hpp"

namespace brigade::bt {

namespace {

/// Sequence, SequenceWithMemory, AsyncSequence, Fallback and AsyncFallback: tick the children in
/// order until one returns `stop` (FAILURE for a sequence, SUCCESS for a fallback), which is the
/// node's result; when all pass, the other one. `memory`: after a failure the next tick resumes at
/// the failed child instead of the first.
class OrderedNode : public ControlNode {
 public:
  OrderedNode(const std::string& name, NodeConfig config, bool sequence, bool memory, bool async)
      : ControlNode(name, std::move(config)),
        stop_(sequence ? NodeStatus::Failure : NodeStatus::Success),
        pass_(sequence ? NodeStatus::Success : NodeStatus::Failure),
        memory_(memory),
        async_(async) {}

 protected:
  NodeStatus tick() override {
    const std::size_t n = children_.size();
    if (!isActive(status())) skipped_ = 0;
    setStatus(NodeStatus::Running);
    while (current_ < n) {
      TreeNode* child = children_[current_];
      const NodeStatus before = child->status();
      const NodeStatus s = child->executeTick();
      if (s == NodeStatus::Running) return s;
      if (s == stop_) {
        if (memory_) {
          for (std::size_t i = current_; i < n; ++i) haltChild(i);
        } else {
          resetChildren();
          current_ = 0;
        }
        return s;
      }
      if (s == pass_) {
        ++current_;
        // BT.CPP (trees always carry a wake-up signal): a child that went from IDLE to done in
        // one tick makes the async and memory variants yield; tickOnce() ticks again.
        if ((async_ || memory_) && before == NodeStatus::Idle && current_ < n) {
          emitWakeUpSignal();
          return NodeStatus::Running;
        }
      } else if (s == NodeStatus::Skipped) {
        ++current_;
        ++skipped_;
      } else {
        idleChild(*this);
      }
    }
    const bool all_skipped = skipped_ == n;
    if (current_ == n) {
      resetChildren();
      current_ = 0;
      skipped_ = 0;
    }
    return all_skipped ? NodeStatus::Skipped : pass_;
  }
  void halt() override {
    if (!memory_) current_ = 0;
    skipped_ = 0;
    ControlNode::halt();
  }

 private:
  NodeStatus stop_, pass_;
  bool memory_, async_;
  std::size_t current_ = 0, skipped_ = 0;
};

/// ReactiveSequence / ReactiveFallback: every tick starts again from the first child; a RUNNING
/// child halts all the others.
class ReactiveNode : public ControlNode {
 public:
  ReactiveNode(const std::string& name, NodeConfig config, bool sequence) : ControlNode(name, std::move(config)), sequence_(sequence) {}

 protected:
  NodeStatus tick() override {
    bool all_skipped = true;
    setStatus(NodeStatus::Running);
    const NodeStatus stop = sequence_ ? NodeStatus::Failure : NodeStatus::Success;
    for (std::size_t i = 0; i < children_.size(); ++i) {
      const NodeStatus s = children_[i]->executeTick();
      all_skipped = all_skipped && s == NodeStatus::Skipped;
      if (s == NodeStatus::Running) {
        for (std::size_t k = 0; k < children_.size(); ++k)
          if (k != i) haltChild(k);
        return NodeStatus::Running;
      }
      if (s == stop) {
        resetChildren();
        return s;
      }
      if (s == NodeStatus::Skipped) haltChild(i);
      if (s == NodeStatus::Idle) idleChild(*this);
    }
    resetChildren();
    return all_skipped ? NodeStatus::Skipped : (sequence_ ? NodeStatus::Success : NodeStatus::Failure);
  }

 private:
  bool sequence_;
};

/// Parallel: ticks every child not yet completed; SUCCESS when success_count children
/// succeeded, FAILURE when failure_count failed or success became impossible. Negative counts
/// count from the number of children (-1: all).
class ParallelNode : public ControlNode {
 public:
  ParallelNode(const std::string& name, NodeConfig config) : ControlNode(name, std::move(config)) {}
  static PortsList providedPorts() {
    return {InputPort<int>("success_count", "-1", "number of children that must succeed (negative: counted from the number of children, -1 = all)"),
            InputPort<int>("failure_count", "1", "number of children that must fail (negative: counted from the number of children)")};
  }

 protected:
  NodeStatus tick() override {
    const int success_threshold = getInput<int>("success_count").value();
    const int failure_threshold = getInput<int>("failure_count").value();
    const std::size_t n = children_.size();
    auto threshold = [n](int t) { return t < 0 ? static_cast<std::size_t>(std::max(static_cast<int>(n) + t + 1, 0)) : static_cast<std::size_t>(t); };
    const std::size_t need_success = threshold(success_threshold), need_failure = threshold(failure_threshold);
    if (n < need_success) throw Error(fmt::format("[{}]: Number of children is less than threshold. Can never succeed.", name()));
    if (n < need_failure) throw Error(fmt::format("[{}]: Number of children is less than threshold. Can never fail.", name()));
    completed_.resize(n, false);
    setStatus(NodeStatus::Running);
    std::size_t skipped = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!completed_[i]) {
        const NodeStatus s = children_[i]->executeTick();
        switch (s) {
          case NodeStatus::Skipped: ++skipped; break;
          case NodeStatus::Success: completed_[i] = true, ++successes_; break;
          case NodeStatus::Failure: completed_[i] = true, ++failures_; break;
          case NodeStatus::Running: break;
          case NodeStatus::Idle: idleChild(*this);
        }
      }
      if (successes_ >= need_success || (success_threshold < 0 && successes_ + skipped >= need_success)) {
        clear();
        resetChildren();
        return NodeStatus::Success;
      }
      if (n - failures_ < need_success || failures_ == need_failure) {
        clear();
        resetChildren();
        return NodeStatus::Failure;
      }
    }
    return skipped == n ? NodeStatus::Skipped : NodeStatus::Running;
  }
  void halt() override {
    clear();
    ControlNode::halt();
  }

 private:
  void clear() {
    std::fill(completed_.begin(), completed_.end(), false);
    successes_ = failures_ = 0;
  }
  std::vector<bool> completed_;
  std::size_t successes_ = 0, failures_ = 0;
};

/// ParallelAll: ticks every child until all completed; FAILURE when at least max_failures failed.
class ParallelAllNode : public ControlNode {
 public:
  ParallelAllNode(const std::string& name, NodeConfig config) : ControlNode(name, std::move(config)) {}
  static PortsList providedPorts() {
    return {InputPort<int>("max_failures", "1", "If the number of children returning FAILURE exceeds this value, ParallelAll returns FAILURE")};
  }

 protected:
  NodeStatus tick() override {
    const int max_failures = getInput<int>("max_failures").value();
    const std::size_t n = children_.size();
    const std::size_t threshold = max_failures < 0 ? static_cast<std::size_t>(std::max(static_cast<int>(n) + max_failures + 1, 0)) : static_cast<std::size_t>(max_failures);
    if (n < threshold) throw Error(fmt::format("[{}]: Number of children is less than threshold. Can never fail.", name()));
    completed_.resize(n, false);
    setStatus(NodeStatus::Running);
    std::size_t skipped = 0, done = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (completed_[i]) continue;
      const NodeStatus s = children_[i]->executeTick();
      switch (s) {
        case NodeStatus::Success: completed_[i] = true; break;
        case NodeStatus::Failure: completed_[i] = true, ++failures_; break;
        case NodeStatus::Running: break;
        case NodeStatus::Skipped: ++skipped; break;
        case NodeStatus::Idle: idleChild(*this);
      }
    }
    for (bool c : completed_) done += c ? 1 : 0;
    if (skipped == n) return NodeStatus::Skipped;
    if (skipped + done >= n) {
      resetChildren();
      std::fill(completed_.begin(), completed_.end(), false);
      const NodeStatus s = failures_ >= threshold ? NodeStatus::Failure : NodeStatus::Success;
      failures_ = 0;
      return s;
    }
    return NodeStatus::Running;
  }
  void halt() override {
    std::fill(completed_.begin(), completed_.end(), false);
    failures_ = 0;
    ControlNode::halt();
  }

 private:
  std::vector<bool> completed_;
  std::size_t failures_ = 0;
};

/// IfThenElse: the first child is the condition; SUCCESS ticks the second, FAILURE the third
/// (or fails without one). The branch keeps running across ticks without re-checking.
class IfThenElseNode : public ControlNode {
 public:
  using ControlNode::ControlNode;

 protected:
  NodeStatus tick() override {
    const std::size_t n = children_.size();
    if (n != 2 && n != 3) throw Error(fmt::format("[{}]: IfThenElseNode must have either 2 or 3 children", name()));
    setStatus(NodeStatus::Running);
    if (branch_ == 0) {
      const NodeStatus c = children_[0]->executeTick();
      if (c == NodeStatus::Running) return c;
      if (c == NodeStatus::Success) branch_ = 1;
      else if (c == NodeStatus::Failure) {
        if (n == 3) branch_ = 2;
        else return c;
      }
    }
    if (branch_ > 0) {
      const NodeStatus s = children_[branch_]->executeTick();
      if (s == NodeStatus::Running) return s;
      resetChildren();
      branch_ = 0;
      return s;
    }
    throw Error(fmt::format("[{}]: Something unexpected happened in IfThenElseNode", name()));
  }
  void halt() override {
    branch_ = 0;
    ControlNode::halt();
  }

 private:
  std::size_t branch_ = 0;
};

/// WhileDoElse: the condition is ticked every time; when it changes, the other branch is halted.
class WhileDoElseNode : public ControlNode {
 public:
  using ControlNode::ControlNode;

 protected:
  NodeStatus tick() override {
    const std::size_t n = children_.size();
    if (n != 2 && n != 3) throw Error(fmt::format("[{}]: WhileDoElseNode must have either 2 or 3 children", name()));
    setStatus(NodeStatus::Running);
    const NodeStatus c = children_[0]->executeTick();
    if (c == NodeStatus::Running) return c;
    NodeStatus s = NodeStatus::Idle;
    if (c == NodeStatus::Success) {
      if (n == 3) haltChild(2);
      s = children_[1]->executeTick();
    } else if (c == NodeStatus::Failure) {
      if (n == 3) {
        haltChild(1);
        s = children_[2]->executeTick();
      } else {
        s = NodeStatus::Failure;
      }
    }
    if (s == NodeStatus::Running) return s;
    resetChildren();
    return s;
  }
};

/// Switch2..6: ticks the child whose case_N equals `variable`, else the last (default) child.
class SwitchNode : public ControlNode {
 public:
  SwitchNode(const std::string& name, NodeConfig config, std::size_t cases) : ControlNode(name, std::move(config)), cases_(cases) {
    for (std::size_t i = 1; i <= cases; ++i) keys_.push_back("case_" + std::to_string(i));
  }
  static PortsList ports(std::size_t cases) {
    PortsList p{InputPort<std::string>("variable")};
    for (std::size_t i = 1; i <= cases; ++i) p.push_back(InputPort<std::string>("case_" + std::to_string(i)));
    return p;
  }

 protected:
  NodeStatus tick() override {
    if (children_.size() != cases_ + 1) throw Error(fmt::format("[{}]: Wrong number of children in SwitchNode; must be (num_cases + default)", name()));
    std::size_t match = cases_;
    if (auto variable = getInput<std::string>("variable")) {
      for (std::size_t i = 0; i < cases_; ++i) {
        auto value = getInput<std::string>(keys_[i]);
        if (value && switchCaseMatches(*variable, *value, config().context ? config().context->enums : nullptr)) {
          match = i;
          break;
        }
      }
    }
    if (running_ >= 0 && static_cast<std::size_t>(running_) != match) haltChild(static_cast<std::size_t>(running_));
    const NodeStatus s = children_[match]->executeTick();
    if (s == NodeStatus::Skipped) {
      running_ = -1;
      return s;
    }
    if (s == NodeStatus::Running) running_ = static_cast<int>(match);
    else {
      resetChildren();
      running_ = -1;
    }
    return s;
  }
  void halt() override {
    running_ = -1;
    ControlNode::halt();
  }

 private:
  std::size_t cases_;
  std::vector<std::string> keys_;
  int running_ = -1;
};

/// TryCatch: children but the last run as a sequence; on a failure the last child (the catch
/// branch) runs and TryCatch fails. With catch_on_halt, halting the try block runs the catch.
class TryCatchNode : public ControlNode {
 public:
  using ControlNode::ControlNode;
  static PortsList providedPorts() {
    return {InputPort<bool>("catch_on_halt", "false", "If true, execute the catch child when the node is halted during the try-block")};
  }

 protected:
  NodeStatus tick() override {
    const std::size_t n = children_.size();
    if (n < 2) throw Error(fmt::format("[{}]: TryCatch requires at least 2 children", name()));
    if (!isActive(status())) {
      skipped_ = 0;
      in_catch_ = false;
    }
    setStatus(NodeStatus::Running);
    const std::size_t tries = n - 1;
    while (true) {
      if (in_catch_) {
        const NodeStatus c = children_.back()->executeTick();
        if (c == NodeStatus::Running) return c;
        resetChildren();
        current_ = 0;
        in_catch_ = false;
        return NodeStatus::Failure;
      }
      bool failed = false;
      while (current_ < tries && !failed) {
        const NodeStatus s = children_[current_]->executeTick();
        switch (s) {
          case NodeStatus::Running: return s;
          case NodeStatus::Failure:
            resetChildren();
            current_ = 0;
            in_catch_ = true;
            failed = true;
            break;
          case NodeStatus::Success: ++current_; break;
          case NodeStatus::Skipped: ++current_, ++skipped_; break;
          case NodeStatus::Idle: idleChild(*this);
        }
      }
      if (failed) continue;
      const bool all_skipped = skipped_ == tries;
      resetChildren();
      current_ = 0;
      skipped_ = 0;
      return all_skipped ? NodeStatus::Skipped : NodeStatus::Success;
    }
  }
  void halt() override {
    const bool catch_on_halt = getInput<bool>("catch_on_halt").value_or(false);
    if (catch_on_halt && !in_catch_ && isActive(status()) && children_.size() >= 2) {
      for (std::size_t i = 0; i + 1 < children_.size(); ++i) haltChild(i);
      if (children_.back()->executeTick() == NodeStatus::Running) haltChild(children_.size() - 1);
    }
    current_ = 0;
    skipped_ = 0;
    in_catch_ = false;
    ControlNode::halt();
  }

 private:
  std::size_t current_ = 0, skipped_ = 0;
  bool in_catch_ = false;
};

template <class Make>
void add(BehaviorTreeFactory& f, const std::string& id, PortsList ports, std::string description, Make make) {
  registerBuiltin(f, NodeKind::Control, id, std::move(ports), std::move(description), [make](const std::string& n, NodeConfig c) -> std::unique_ptr<TreeNode> { return make(n, std::move(c)); });
}

}  // namespace

std::unique_ptr<TreeNode> makeSequenceNode(const std::string& name, NodeConfig config) {
  return std::make_unique<OrderedNode>(name, std::move(config), true, false, false);
}

bool switchCaseMatches(const std::string& a, const std::string& b, const ScriptEnums* enums) {
  if (a == b) return true;
  auto toInt = [enums](const std::string& s, std::int64_t& out) {
    if (enums)
      if (auto it = enums->find(s); it != enums->end()) return out = it->second, true;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && p == s.data() + s.size();
  };
  std::int64_t ia = 0, ib = 0;
  if (toInt(a, ia) && toInt(b, ib) && ia == ib) return true;
  auto toReal = [enums](const std::string& s, double& out) {
    if (enums)
      if (auto it = enums->find(s); it != enums->end()) return out = static_cast<double>(it->second), true;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && p == s.data() + s.size();
  };
  double ra = 0, rb = 0;
  return toReal(a, ra) && toReal(b, rb) && std::abs(ra - rb) <= static_cast<double>(std::numeric_limits<float>::epsilon());
}

void registerControlNodes(BehaviorTreeFactory& f) {
  auto make = [](auto construct) { return construct; };
  add(f, "Sequence", {}, "Ticks its children in order until one fails", make([](const std::string& n, NodeConfig c) { return std::make_unique<OrderedNode>(n, std::move(c), true, false, false); }));
  add(f, "AsyncSequence", {}, "A Sequence that returns RUNNING after each succeeding child", make([](const std::string& n, NodeConfig c) { return std::make_unique<OrderedNode>(n, std::move(c), true, false, true); }));
  add(f, "SequenceWithMemory", {}, "A Sequence that does not tick again the children that succeeded", make([](const std::string& n, NodeConfig c) { return std::make_unique<OrderedNode>(n, std::move(c), true, true, false); }));
  add(f, "ReactiveSequence", {}, "A Sequence that starts again from the first child at every tick", make([](const std::string& n, NodeConfig c) { return std::make_unique<ReactiveNode>(n, std::move(c), true); }));
  add(f, "Fallback", {}, "Ticks its children in order until one succeeds", make([](const std::string& n, NodeConfig c) { return std::make_unique<OrderedNode>(n, std::move(c), false, false, false); }));
  add(f, "AsyncFallback", {}, "A Fallback that returns RUNNING after each failing child", make([](const std::string& n, NodeConfig c) { return std::make_unique<OrderedNode>(n, std::move(c), false, false, true); }));
  add(f, "ReactiveFallback", {}, "A Fallback that starts again from the first child at every tick", make([](const std::string& n, NodeConfig c) { return std::make_unique<ReactiveNode>(n, std::move(c), false); }));
  add(f, "Parallel", ParallelNode::providedPorts(), "Ticks all children; succeeds or fails on thresholds", make([](const std::string& n, NodeConfig c) { return std::make_unique<ParallelNode>(n, std::move(c)); }));
  add(f, "ParallelAll", ParallelAllNode::providedPorts(), "Ticks all children until all completed", make([](const std::string& n, NodeConfig c) { return std::make_unique<ParallelAllNode>(n, std::move(c)); }));
  add(f, "IfThenElse", {}, "Condition, then-branch and optional else-branch", make([](const std::string& n, NodeConfig c) { return std::make_unique<IfThenElseNode>(n, std::move(c)); }));
  add(f, "WhileDoElse", {}, "A reactive IfThenElse: the condition is checked at every tick", make([](const std::string& n, NodeConfig c) { return std::make_unique<WhileDoElseNode>(n, std::move(c)); }));
  add(f, "TryCatch", TryCatchNode::providedPorts(), "A Sequence whose failure runs the last child", make([](const std::string& n, NodeConfig c) { return std::make_unique<TryCatchNode>(n, std::move(c)); }));
  for (std::size_t cases = 2; cases <= 6; ++cases)
    add(f, "Switch" + std::to_string(cases), SwitchNode::ports(cases), "Ticks the child whose case matches the variable",
        [cases](const std::string& n, NodeConfig c) { return std::make_unique<SwitchNode>(n, std::move(c), cases); });
}

}  // namespace brigade::bt
