// The decorators, with BT.CPP 4.10's semantics. Time (Timeout, Delay) is the tree's clock,
// checked when the node is ticked: a timed-out child is halted at the first tick after the
// deadline, where BT.CPP's timer thread halts it at the deadline itself.

#include <deque>

#include <fmt/format.h>

#include "brigade/bt/factory.hpp"
#include "builtin_nodes.hpp"

namespace brigade::bt {

namespace {

class InverterNode : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;

 protected:
  NodeStatus tick() override {
    setStatus(NodeStatus::Running);
    const NodeStatus s = child()->executeTick();
    switch (s) {
      case NodeStatus::Success: resetChild(); return NodeStatus::Failure;
      case NodeStatus::Failure: resetChild(); return NodeStatus::Success;
      case NodeStatus::Running:
      case NodeStatus::Skipped: return s;
      case NodeStatus::Idle: idleChild(*this);
    }
    return status();
  }
};

/// ForceSuccess / ForceFailure: a completed child's result replaced.
class ForceNode : public DecoratorNode {
 public:
  ForceNode(const std::string& name, NodeConfig config, NodeStatus forced) : DecoratorNode(name, std::move(config)), forced_(forced) {}

 protected:
  NodeStatus tick() override {
    setStatus(NodeStatus::Running);
    const NodeStatus s = child()->executeTick();
    if (isCompleted(s)) {
      resetChild();
      return forced_;
    }
    return s;
  }

 private:
  NodeStatus forced_;
};

/// Repeat (num_cycles successes) and RetryUntilSuccessful (num_attempts failures); -1: forever.
class LoopNode : public DecoratorNode {
 public:
  LoopNode(const std::string& name, NodeConfig config, bool retry) : DecoratorNode(name, std::move(config)), retry_(retry) {}

 protected:
  NodeStatus tick() override {
    const char* port = retry_ ? "num_attempts" : "num_cycles";
    auto n = getInput<int>(port);
    if (!n) throw Error(fmt::format("Missing parameter [{}] in {}", port, retry_ ? "RetryNode" : "RepeatNode"));
    int limit = *n;
    // Retry counts failures until a success; Repeat counts successes until a failure.
    const NodeStatus again = retry_ ? NodeStatus::Failure : NodeStatus::Success;
    const NodeStatus done = retry_ ? NodeStatus::Success : NodeStatus::Failure;
    bool loop = count_ < limit || limit == -1;
    setStatus(NodeStatus::Running);
    while (loop) {
      const NodeStatus before = child()->status();
      const NodeStatus s = child()->executeTick();
      if (s == again) {
        ++count_;
        if (retry_) limit = getInput<int>(port).value_or(limit);  // BT.CPP re-reads num_attempts
        loop = count_ < limit || limit == -1;
        resetChild();
        if (before == NodeStatus::Idle && loop) {
          // BT.CPP yields here (its trees always have a wake-up signal); tickOnce() ticks again.
          emitWakeUpSignal();
          return NodeStatus::Running;
        }
      } else if (s == done) {
        count_ = 0;
        resetChild();
        return s;
      } else if (s == NodeStatus::Running) {
        return s;
      } else if (s == NodeStatus::Skipped) {
        resetChild();
        return s;
      } else {
        idleChild(*this);
      }
    }
    count_ = 0;
    return again;
  }
  void halt() override {
    count_ = 0;
    DecoratorNode::halt();
  }

 private:
  bool retry_;
  int count_ = 0;
};

class KeepRunningUntilFailureNode : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;

 protected:
  NodeStatus tick() override {
    setStatus(NodeStatus::Running);
    const NodeStatus s = child()->executeTick();
    switch (s) {
      case NodeStatus::Failure: resetChild(); return NodeStatus::Failure;
      case NodeStatus::Success: resetChild(); return NodeStatus::Running;
      case NodeStatus::Running: return NodeStatus::Running;
      default: break;
    }
    return status();
  }
};

/// Timeout and Delay: a deadline on the tree's clock, set at the first tick.
class TimedDecorator : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;

 protected:
  /// Ticks the child; a completed child is reset and the deadline cleared.
  NodeStatus tickChild() {
    const NodeStatus s = child()->executeTick();
    if (isCompleted(s)) {
      started_ = false;
      resetChild();
    }
    return s;
  }
  void startDeadline(unsigned msec) {
    started_ = true;
    setStatus(NodeStatus::Running);
    deadline_ = now() + std::chrono::milliseconds(msec);
  }
  void halt() override {
    started_ = false;
    DecoratorNode::halt();
  }
  bool started_ = false;
  Time deadline_;
};

class TimeoutNode : public TimedDecorator {
 public:
  using TimedDecorator::TimedDecorator;
  static PortsList providedPorts() {
    return {required(InputPort<unsigned>("msec", "After a certain amount of time, halt() the child if it is still running."))};
  }

 protected:
  NodeStatus tick() override {
    auto msec = getInput<unsigned>("msec");
    if (!msec) throw Error("Missing parameter [msec] in TimeoutNode");
    if (!started_) {
      startDeadline(*msec);
      armed_ = *msec > 0;
    } else if (armed_ && now() >= deadline_ && child()->status() == NodeStatus::Running) {
      resetChild();
      started_ = false;
      return NodeStatus::Failure;
    }
    return tickChild();
  }

 private:
  bool armed_ = false;
};

class DelayNode : public TimedDecorator {
 public:
  using TimedDecorator::TimedDecorator;
  static PortsList providedPorts() { return {required(InputPort<unsigned>("delay_msec", "Tick the child after a few milliseconds"))}; }

 protected:
  NodeStatus tick() override {
    auto msec = getInput<unsigned>("delay_msec");
    if (!msec) throw Error("Missing parameter [delay_msec] in DelayNode");
    if (!started_) startDeadline(*msec);
    if (now() < deadline_) return NodeStatus::Running;
    return tickChild();
  }
};

class RunOnceNode : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;
  static PortsList providedPorts() {
    return {InputPort<bool>("then_skip", "true", "If true, skip after the first execution, otherwise return the same NodeStatus returned once by the child.")};
  }

 protected:
  NodeStatus tick() override {
    const bool skip = getInput<bool>("then_skip").value_or(true);
    if (done_) return skip ? NodeStatus::Skipped : returned_;
    setStatus(NodeStatus::Running);
    const NodeStatus s = child()->executeTick();
    if (isCompleted(s)) {
      done_ = true;
      returned_ = s;
      resetChild();
    }
    return s;
  }

 private:
  bool done_ = false;
  NodeStatus returned_ = NodeStatus::Idle;
};

/// Precondition: ticks the child while the `if` script holds (checked until the child runs);
/// otherwise returns `else`.
class PreconditionNode : public DecoratorNode {
 public:
  PreconditionNode(const std::string& name, NodeConfig config) : DecoratorNode(name, std::move(config)) { load(); }
  static PortsList providedPorts() {
    return {required(InputPort<std::string>("if")), InputPort<NodeStatus>("else", "FAILURE", "Return status if condition is false")};
  }

 protected:
  NodeStatus tick() override {
    load();
    auto otherwise = getInput<NodeStatus>("else");
    if (!otherwise) throw Error("Missing parameter [else] in Precondition");
    ScriptContext ctx = scriptContext();
    if (!running_) running_ = script_.evaluateCondition(ctx);
    if (!running_) return *otherwise;
    const NodeStatus s = child()->executeTick();
    if (isCompleted(s)) {
      resetChild();
      running_ = false;
    }
    return s;
  }
  void halt() override {
    running_ = false;
    DecoratorNode::halt();
  }

 private:
  void load() {
    auto code = getInput<std::string>("if");
    if (!code) throw Error("Missing parameter [if] in Precondition");
    if (!script_.empty() && *code == script_.code()) return;
    script_ = Script::parse(*code);
  }
  Script script_;
  bool running_ = false;
};

/// LoopInt/LoopBool/LoopDouble/LoopString: pops the next value of `queue` into `value` and ticks
/// the child, RUNNING after each value; when the queue is empty, `if_empty`. A literal queue is
/// "a;b;c"; an entry may hold such a string, a std::vector<T> or a shared std::deque<T> (which
/// the loop consumes, as BT.CPP's SharedQueue).
template <class T>
class QueueLoopNode : public DecoratorNode {
 public:
  QueueLoopNode(const std::string& name, NodeConfig config) : DecoratorNode(name, std::move(config)) {
    if (const PortBinding* b = binding("queue"); b && b->key.empty()) static_queue_ = parse(b->literal);
  }
  static PortsList providedPorts() {
    return {required(BidirectionalPort("queue")), InputPort<NodeStatus>("if_empty", "SUCCESS", "Status to return if queue is empty: SUCCESS, FAILURE, SKIPPED"),
            OutputPort<T>("value")};
  }

 protected:
  NodeStatus tick() override {
    bool popped = false;
    if (status() == NodeStatus::Idle) {
      child_running_ = false;
      queue_.reset();
      if (static_queue_) queue_ = std::make_shared<std::deque<T>>(*static_queue_);
    }
    if (!child_running_) {
      if (!static_queue_) load();
      if (queue_ && !queue_->empty()) {
        T v = std::move(queue_->front());
        queue_->pop_front();
        popped = true;
        setOutput("value", v);
      }
    }
    if (!popped && !child_running_) return getInput<NodeStatus>("if_empty").value();
    if (status() == NodeStatus::Idle) setStatus(NodeStatus::Running);
    const NodeStatus s = child()->executeTick();
    child_running_ = s == NodeStatus::Running;
    if (isCompleted(s)) resetChild();
    return s == NodeStatus::Failure ? NodeStatus::Failure : NodeStatus::Running;
  }
  void halt() override {
    child_running_ = false;
    DecoratorNode::halt();
  }

 private:
  static std::shared_ptr<std::deque<T>> parse(std::string_view text) {
    auto out = std::make_shared<std::deque<T>>();
    std::size_t start = 0;
    while (start <= text.size() && !text.empty()) {
      const std::size_t end = std::min(text.find(';', start), text.size());
      out->push_back(valueAs<T>(Value(std::string(text.substr(start, end - start)))));
      start = end + 1;
    }
    return out;
  }
  void load() {
    const PortBinding* b = binding("queue");
    const Blackboard::Entry* e = b ? (b->entry ? b->entry : config().blackboard->getEntry(b->key)) : nullptr;
    if (!e || e->value.empty()) return;
    const Value& v = e->value;
    if (v.kind() == Value::Kind::Other) {
      if (const auto* shared = std::any_cast<std::shared_ptr<std::deque<T>>>(&v.asObject())) {
        queue_ = *shared;  // consumed in place, as BT.CPP's SharedQueue
        return;
      }
      if (!queue_)
        if (const auto* vec = std::any_cast<std::vector<T>>(&v.asObject())) queue_ = std::make_shared<std::deque<T>>(vec->begin(), vec->end());
      if (queue_) return;
    } else if (v.isString()) {
      if (!queue_) queue_ = parse(v.asString());
      return;
    }
    if (!queue_) throw Error(fmt::format("node [{}]: port 'queue' must contain a shared deque, a vector or a string", name()));
  }
  bool child_running_ = false;
  std::shared_ptr<std::deque<T>> static_queue_, queue_;
};

/// SkipUnlessUpdated / WaitValueUpdate: tick the child only when `entry` was written since the
/// last time (else SKIPPED, or RUNNING); a running child is ticked to completion.
class EntryUpdatedDecorator : public DecoratorNode {
 public:
  EntryUpdatedDecorator(const std::string& name, NodeConfig config, NodeStatus if_not_updated)
      : DecoratorNode(name, std::move(config)), if_not_(if_not_updated), key_(entryKeyOf(*this)) {}
  static PortsList providedPorts() { return {required(InputPort("entry", "Entry to check"))}; }

 protected:
  NodeStatus tick() override {
    if (running_) {
      const NodeStatus s = child()->executeTick();
      running_ = s == NodeStatus::Running;
      return s;
    }
    const Blackboard::Entry* e = config().blackboard->getEntry(key_);
    if (!e) return if_not_;
    const std::uint64_t previous = seen_;
    seen_ = e->sequence_id;
    if (previous == seen_) return if_not_;
    const NodeStatus s = child()->executeTick();
    running_ = s == NodeStatus::Running;
    return s;
  }
  void halt() override {
    running_ = false;
    DecoratorNode::halt();
  }

 private:
  NodeStatus if_not_;
  std::string key_;
  std::uint64_t seen_ = 0;
  bool running_ = false;
};

class SubTreeNode : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;
  NodeKind kind() const override { return NodeKind::SubTree; }

 protected:
  NodeStatus tick() override {
    if (status() == NodeStatus::Idle) setStatus(NodeStatus::Running);
    const NodeStatus s = child()->executeTick();
    if (isCompleted(s)) resetChild();
    return s;
  }
};

template <class Make>
void add(BehaviorTreeFactory& f, const std::string& id, PortsList ports, std::string description, Make make) {
  registerBuiltin(f, NodeKind::Decorator, id, std::move(ports), std::move(description), [make](const std::string& n, NodeConfig c) -> std::unique_ptr<TreeNode> { return make(n, std::move(c)); });
}

}  // namespace

std::unique_ptr<TreeNode> makeSubTreeNode(const std::string& name, NodeConfig config) {
  auto node = std::make_unique<SubTreeNode>(name, std::move(config));
  node->setRegistrationId("SubTree");
  return node;
}

void registerDecoratorNodes(BehaviorTreeFactory& f) {
  using C = NodeConfig;
  using S = std::string;
  add(f, "Inverter", {}, "SUCCESS becomes FAILURE and the other way round", [](const S& n, C c) { return std::make_unique<InverterNode>(n, std::move(c)); });
  add(f, "ForceSuccess", {}, "A completed child succeeds", [](const S& n, C c) { return std::make_unique<ForceNode>(n, std::move(c), NodeStatus::Success); });
  add(f, "ForceFailure", {}, "A completed child fails", [](const S& n, C c) { return std::make_unique<ForceNode>(n, std::move(c), NodeStatus::Failure); });
  add(f, "Repeat", {required(InputPort<int>("num_cycles", "Repeat a successful child up to N times. Use -1 to create an infinite loop."))}, "Repeats a succeeding child",
      [](const S& n, C c) { return std::make_unique<LoopNode>(n, std::move(c), false); });
  add(f, "RetryUntilSuccessful", {required(InputPort<int>("num_attempts", "Execute again a failing child up to N times. Use -1 to create an infinite loop."))},
      "Retries a failing child", [](const S& n, C c) { return std::make_unique<LoopNode>(n, std::move(c), true); });
  add(f, "KeepRunningUntilFailure", {}, "RUNNING while the child succeeds", [](const S& n, C c) { return std::make_unique<KeepRunningUntilFailureNode>(n, std::move(c)); });
  add(f, "Timeout", TimeoutNode::providedPorts(), "Halts the child after msec", [](const S& n, C c) { return std::make_unique<TimeoutNode>(n, std::move(c)); });
  add(f, "Delay", DelayNode::providedPorts(), "Ticks the child after delay_msec", [](const S& n, C c) { return std::make_unique<DelayNode>(n, std::move(c)); });
  add(f, "RunOnce", RunOnceNode::providedPorts(), "Ticks the child until it completes once", [](const S& n, C c) { return std::make_unique<RunOnceNode>(n, std::move(c)); });
  add(f, "LoopInt", QueueLoopNode<int>::providedPorts(), "Ticks the child once per value of a queue", [](const S& n, C c) { return std::make_unique<QueueLoopNode<int>>(n, std::move(c)); });
  add(f, "LoopBool", QueueLoopNode<bool>::providedPorts(), "Ticks the child once per value of a queue", [](const S& n, C c) { return std::make_unique<QueueLoopNode<bool>>(n, std::move(c)); });
  add(f, "LoopDouble", QueueLoopNode<double>::providedPorts(), "Ticks the child once per value of a queue", [](const S& n, C c) { return std::make_unique<QueueLoopNode<double>>(n, std::move(c)); });
  add(f, "LoopString", QueueLoopNode<std::string>::providedPorts(), "Ticks the child once per value of a queue",
      [](const S& n, C c) { return std::make_unique<QueueLoopNode<std::string>>(n, std::move(c)); });
  add(f, "SkipUnlessUpdated", EntryUpdatedDecorator::providedPorts(), "Ticks the child only when the entry was written (else SKIPPED)",
      [](const S& n, C c) { return std::make_unique<EntryUpdatedDecorator>(n, std::move(c), NodeStatus::Skipped); });
  add(f, "WaitValueUpdate", EntryUpdatedDecorator::providedPorts(), "RUNNING until the entry is written, then ticks the child",
      [](const S& n, C c) { return std::make_unique<EntryUpdatedDecorator>(n, std::move(c), NodeStatus::Running); });
  add(f, "Precondition", PreconditionNode::providedPorts(), "Ticks the child when the script holds", [](const S& n, C c) { return std::make_unique<PreconditionNode>(n, std::move(c)); });
}

}  // namespace brigade::bt
