#include "brigade/bt/tree_node.hpp"

#include <chrono>

#include <fmt/format.h>

#include "brigade/bt/action_node.hpp"
#include "brigade/bt/control_node.hpp"
#include "brigade/bt/decorator_node.hpp"

namespace brigade::bt {

Time TreeContext::now() const {
  if (clock) return clock->now();
  using namespace std::chrono;
  return Time{duration_cast<nanoseconds>(steady_clock::now().time_since_epoch()).count()};
}

TreeNode::TreeNode(std::string name, NodeConfig config) : name_(std::move(name)), config_(std::move(config)) {}
TreeNode::~TreeNode() = default;

void TreeNode::setStatus(NodeStatus s) {
  if (s == NodeStatus::Idle) throw Error(fmt::format("Node [{}]: a node may not set its status to IDLE (use resetStatus())", name_));
  const NodeStatus previous = status_;
  status_ = s;
  if (previous != s && config_.context && !config_.context->observers.empty()) {
    const Time t = config_.context->now();
    for (auto* o : config_.context->observers) o->onStatusChange(t, *this, previous, s);
  }
}

void TreeNode::resetStatus() {
  const NodeStatus previous = status_;
  status_ = NodeStatus::Idle;
  if (previous != NodeStatus::Idle && config_.context && !config_.context->observers.empty()) {
    const Time t = config_.context->now();
    for (auto* o : config_.context->observers) o->onStatusChange(t, *this, previous, NodeStatus::Idle);
  }
}

std::optional<NodeStatus> TreeNode::checkPreConditions() {
  auto& pre = config_.conditions->pre;
  ScriptContext ctx = scriptContext();
  // In BT.CPP's order; _failureIf, _successIf and _skipIf only when the node is not running,
  // _while also while it runs (false then halts it and skips).
  for (int i = 0; i < NodeConditions::PreCount; ++i) {
    if (!pre[static_cast<std::size_t>(i)]) continue;
    const Script& s = *pre[static_cast<std::size_t>(i)];
    if (status_ == NodeStatus::Idle || status_ == NodeStatus::Skipped) {
      const bool holds = s.evaluateCondition(ctx);
      if (holds) {
        if (i == NodeConditions::FailureIf) return NodeStatus::Failure;
        if (i == NodeConditions::SuccessIf) return NodeStatus::Success;
        if (i == NodeConditions::SkipIf) return NodeStatus::Skipped;
      } else if (i == NodeConditions::While) {
        return NodeStatus::Skipped;
      }
    } else if (status_ == NodeStatus::Running && i == NodeConditions::While) {
      if (!s.evaluateCondition(ctx)) {
        haltNode();
        return NodeStatus::Skipped;
      }
    }
  }
  return std::nullopt;
}

void TreeNode::runPostConditions(NodeStatus s) {
  auto& post = config_.conditions->post;
  ScriptContext ctx = scriptContext();
  if (s == NodeStatus::Success && post[NodeConditions::OnSuccess]) post[NodeConditions::OnSuccess]->evaluate(ctx);
  else if (s == NodeStatus::Failure && post[NodeConditions::OnFailure]) post[NodeConditions::OnFailure]->evaluate(ctx);
  if (post[NodeConditions::Always]) post[NodeConditions::Always]->evaluate(ctx);
}

NodeStatus TreeNode::executeTick() {
  NodeStatus result;
  if (config_.conditions) {
    if (auto pre = checkPreConditions()) result = *pre;
    else result = tick();
    if (isCompleted(result)) runPostConditions(result);
  } else {
    result = tick();
  }
  // A skipped node stays IDLE; its parent is told SKIPPED.
  if (result != NodeStatus::Skipped) setStatus(result);
  if (kind() == NodeKind::Decorator || kind() == NodeKind::SubTree) {
    // As BT.CPP's DecoratorNode::executeTick: a completed child is reset at once.
    TreeNode* c = children_.empty() ? nullptr : children_.front();
    if (c && isCompleted(c->status())) c->resetStatus();
  }
  return result;
}

void TreeNode::haltNode() {
  halt();
  resetStatus();
  if (config_.conditions && config_.conditions->post[NodeConditions::OnHalted]) {
    ScriptContext ctx = scriptContext();
    config_.conditions->post[NodeConditions::OnHalted]->evaluate(ctx);
  }
}

const PortBinding* TreeNode::binding(std::string_view port) const {
  for (const auto& b : config_.ports)
    if (b.name == port) return &b;
  return nullptr;
}

Expected<Value> TreeNode::inputValue(std::string_view port, const TypeRef& want) const {
  const PortBinding* b = binding(port);
  if (!b) return PortError{fmt::format("node [{}] has no input port [{}] set (and no default)", name_, port)};
  if (b->info && b->info->direction == PortDirection::Output) return PortError{fmt::format("node [{}]: [{}] is an output port", name_, port)};
  if (b->entry) {
    if (b->entry->value.empty()) return PortError{fmt::format("node [{}] port [{}]: the blackboard entry [{}] is empty", name_, port, b->key)};
    return b->entry->value;
  }
  if (!b->key.empty()) {
    // A reference created after the tree (by a script in another subtree): look it up now.
    const Blackboard::Entry* e = config_.blackboard->getEntry(b->key);
    if (!e || e->value.empty()) return PortError{fmt::format("node [{}] port [{}]: the blackboard entry [{}] is empty", name_, port, b->key)};
    return e->value;
  }
  if (!b->parsed) {
    const TypeRef& t = (b->info && b->info->type->strongly_typed) ? b->info->type : want;
    try {
      b->parsed = (t && t->from_string) ? t->from_string(b->literal) : Value(b->literal);
    } catch (const ConversionError& e) {
      return PortError{fmt::format("node [{}] port [{}]: {}", name_, port, e.what())};
    }
  }
  return *b->parsed;
}

Expected<bool> TreeNode::outputValue(std::string_view port, Value v, const TypeRef& as) {
  const PortBinding* b = binding(port);
  if (!b) return PortError{fmt::format("node [{}] has no output port [{}] set", name_, port)};
  if (b->info && b->info->direction == PortDirection::Input) return PortError{fmt::format("node [{}]: [{}] is an input port", name_, port)};
  Blackboard::Entry* e = b->entry;
  if (!e && !b->key.empty()) e = &config_.blackboard->createEntry(b->key, b->info ? b->info->type : anyType());
  if (!e) return PortError{fmt::format("node [{}] output port [{}] is not a blackboard reference ('{}')", name_, port, b->literal)};
  try {
    Blackboard::write(*e, std::move(v), now(), as);
  } catch (const ConversionError& ex) {
    return PortError{fmt::format("node [{}] port [{}] -> [{}] (type [{}]): {}", name_, port, b->key, e->type ? e->type->name : "?", ex.what())};
  }
  return true;
}

// ---- ControlNode, DecoratorNode, StatefulActionNode -------------------------------------------

void ControlNode::resetChildren() {
  for (auto* c : children_) {
    if (c->status() == NodeStatus::Running) c->haltNode();
    c->resetStatus();
  }
}

void ControlNode::haltChild(std::size_t i) {
  TreeNode* c = children_[i];
  if (c->status() == NodeStatus::Running) c->haltNode();
  c->resetStatus();
}

void DecoratorNode::setChild(TreeNode* c) {
  if (!children_.empty()) throw Error(fmt::format("Decorator [{}] has already a child assigned", name()));
  children_.push_back(c);
}

void DecoratorNode::resetChild() {
  TreeNode* c = child();
  if (!c) return;
  if (c->status() == NodeStatus::Running) c->haltNode();
  c->resetStatus();
}

NodeStatus StatefulActionNode::tick() {
  const NodeStatus previous = status();
  if (previous == NodeStatus::Idle) {
    const NodeStatus s = onStart();
    if (s == NodeStatus::Idle) throw Error(fmt::format("StatefulActionNode [{}]: onStart() returned IDLE", name()));
    return s;
  }
  if (previous == NodeStatus::Running) {
    const NodeStatus s = onRunning();
    if (s == NodeStatus::Idle) throw Error(fmt::format("StatefulActionNode [{}]: onRunning() returned IDLE", name()));
    return s;
  }
  return previous;
}

void StatefulActionNode::halt() {
  if (status() == NodeStatus::Running) onHalted();
}

}  // namespace brigade::bt
