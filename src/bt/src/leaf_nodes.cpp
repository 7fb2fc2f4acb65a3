// The built-in leaves: AlwaysSuccess, AlwaysFailure, SetBlackboard, Sleep, Script and
// ScriptCondition.

#include <fmt/format.h>

#include "brigade/bt/factory.hpp"
#include "builtin_nodes.hpp"

namespace brigade::bt {

namespace {

class ConstantNode : public SyncActionNode {
 public:
  ConstantNode(const std::string& name, NodeConfig config, NodeStatus s) : SyncActionNode(name, std::move(config)), s_(s) {}

 protected:
  NodeStatus tick() override { return s_; }

 private:
  NodeStatus s_;
};

class SetBlackboardNode : public SyncActionNode {
 public:
  using SyncActionNode::SyncActionNode;
  static PortsList providedPorts() {
    return {required(InputPort("value", "Value to be written into the output_key")),
            required(BidirectionalPort("output_key", "Name of the blackboard entry where the value should be written"))};
  }

 protected:
  NodeStatus tick() override {
    auto key = getInput<std::string>("output_key");
    if (!key) throw Error("missing port [output_key]");
    const PortBinding* value = binding("value");
    if (!value) throw Error("missing port [value]");
    Blackboard& bb = *config().blackboard;
    Blackboard::Entry* dst = bb.getEntry(*key);
    Value out;
    if (!value->key.empty()) {
      const Blackboard::Entry* src = value->entry ? value->entry : bb.getEntry(value->key);
      if (!src) throw Error("Can't find the port referred by [value]");
      if (!dst) dst = &bb.createEntry(*key, src->type);
      out = src->value;
    } else {
      out = Value(value->literal);
    }
    if (out.empty()) return NodeStatus::Failure;
    if (!dst) dst = &bb.createEntry(*key, anyType());
    try {
      Blackboard::write(*dst, std::move(out), now());
    } catch (const ConversionError& e) {
      throw Error(fmt::format("Can't convert string [{}] to type [{}]: {}", value->literal, dst->type->name, e.what()));
    }
    return NodeStatus::Success;
  }
};

class SleepNode : public StatefulActionNode {
 public:
  using StatefulActionNode::StatefulActionNode;
  static PortsList providedPorts() { return {required(InputPort<unsigned>("msec"))}; }
  NodeStatus onStart() override {
    auto msec = getInput<unsigned>("msec");
    if (!msec) throw Error("Missing parameter [msec] in SleepNode");
    if (*msec == 0) return NodeStatus::Success;
    deadline_ = now() + std::chrono::milliseconds(*msec);
    return NodeStatus::Running;
  }
  NodeStatus onRunning() override { return now() >= deadline_ ? NodeStatus::Success : NodeStatus::Running; }
  void onHalted() override {}

 private:
  Time deadline_;
};

/// Script (always SUCCESS) and ScriptCondition (SUCCESS when the script holds). The code is
/// parsed when the node is created, so a bad script fails tree creation.
class ScriptNode : public TreeNode {
 public:
  ScriptNode(const std::string& name, NodeConfig config, bool condition) : TreeNode(name, std::move(config)), condition_(condition) { load(); }
  NodeKind kind() const override { return condition_ ? NodeKind::Condition : NodeKind::Action; }
  static PortsList ports(bool condition) {
    return {required(InputPort<std::string>("code", condition ? "Piece of code that can be parsed. Must return false or true" : "Piece of code that can be parsed"))};
  }

 protected:
  NodeStatus tick() override {
    load();
    ScriptContext ctx = scriptContext();
    if (condition_) return script_.evaluateCondition(ctx) ? NodeStatus::Success : NodeStatus::Failure;
    script_.evaluate(ctx);
    return NodeStatus::Success;
  }

 private:
  void load() {
    const PortBinding* b = binding("code");
    if (b && b->key.empty()) {
      if (script_.empty()) script_ = Script::parse(b->literal);
      return;
    }
    auto code = getInput<std::string>("code");
    if (!code) throw Error(fmt::format("Missing port [code] in {}", condition_ ? "ScriptCondition" : "Script"));
    if (script_.empty() || *code != script_.code()) script_ = Script::parse(*code);
  }
  bool condition_;
  Script script_;
};

/// WasEntryUpdated: SUCCESS when `entry` was written since this node last looked.
class EntryUpdatedNode : public SyncActionNode {
 public:
  EntryUpdatedNode(const std::string& name, NodeConfig config) : SyncActionNode(name, std::move(config)), key_(entryKeyOf(*this)) {}
  static PortsList providedPorts() { return {required(InputPort("entry", "Entry to check"))}; }

 protected:
  NodeStatus tick() override {
    const Blackboard::Entry* e = config().blackboard->getEntry(key_);
    if (!e) return NodeStatus::Failure;
    const std::uint64_t previous = seen_;
    seen_ = e->sequence_id;
    return previous != seen_ ? NodeStatus::Success : NodeStatus::Failure;
  }

 private:
  std::string key_;
  std::uint64_t seen_ = 0;
};

void add(BehaviorTreeFactory& f, NodeKind kind, const std::string& id, PortsList ports, std::string description, BehaviorTreeFactory::Builder make) {
  registerBuiltin(f, kind, id, std::move(ports), std::move(description), std::move(make));
}

}  // namespace

void registerLeafNodes(BehaviorTreeFactory& f) {
  using C = NodeConfig;
  using S = std::string;
  add(f, NodeKind::Action, "AlwaysSuccess", {}, "Returns SUCCESS", [](const S& n, C c) { return std::make_unique<ConstantNode>(n, std::move(c), NodeStatus::Success); });
  add(f, NodeKind::Action, "AlwaysFailure", {}, "Returns FAILURE", [](const S& n, C c) { return std::make_unique<ConstantNode>(n, std::move(c), NodeStatus::Failure); });
  add(f, NodeKind::Action, "SetBlackboard", SetBlackboardNode::providedPorts(), "Writes a value into a blackboard entry",
      [](const S& n, C c) { return std::make_unique<SetBlackboardNode>(n, std::move(c)); });
  add(f, NodeKind::Action, "WasEntryUpdated", EntryUpdatedNode::providedPorts(), "SUCCESS when the entry was written since the last tick",
      [](const S& n, C c) { return std::make_unique<EntryUpdatedNode>(n, std::move(c)); });
  add(f, NodeKind::Action, "Sleep", SleepNode::providedPorts(), "RUNNING for msec of tree time", [](const S& n, C c) { return std::make_unique<SleepNode>(n, std::move(c)); });
  add(f, NodeKind::Action, "Script", ScriptNode::ports(false), "Runs a script; SUCCESS", [](const S& n, C c) { return std::make_unique<ScriptNode>(n, std::move(c), false); });
  add(f, NodeKind::Condition, "ScriptCondition", ScriptNode::ports(true), "SUCCESS when the script holds",
      [](const S& n, C c) { return std::make_unique<ScriptNode>(n, std::move(c), true); });
}

}  // namespace brigade::bt
