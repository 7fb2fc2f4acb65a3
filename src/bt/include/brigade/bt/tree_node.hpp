#pragma once
// The base of every node: status, ports, pre/post conditions, halting.
//
// Unlike BT.CPP, a tick takes no mutex and reads no clock: a tree is ticked from one thread, and
// time and status observers are consulted only when a logger is attached. Ports are bound when
// the tree is created (a literal, or a pointer to the blackboard entry it names).

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "brigade/bt/blackboard.hpp"
#include "brigade/bt/ports.hpp"
#include "brigade/bt/script.hpp"
#include "brigade/bt/status.hpp"
#include "brigade/core/clock.hpp"

namespace brigade::bt {

class TreeNode;

/// Told of every status change (loggers, Groot2).
class StatusObserver {
 public:
  virtual ~StatusObserver() = default;
  virtual void onStatusChange(Time when, const TreeNode& node, NodeStatus previous, NodeStatus status) = 0;
};

/// What all nodes of one tree share.
struct TreeContext {
  const Clock* clock = nullptr;  ///< tree time (simulated in trials); null: steady wall time
  std::vector<StatusObserver*> observers;
  const ScriptEnums* enums = nullptr;
  bool wake_up = false;  ///< a node asked to be ticked again at once (emitWakeUpSignal)
  Time now() const;
};

/// A port of one node instance: where its value comes from.
struct PortBinding {
  const PortInfo* info = nullptr;  ///< the manifest's declaration (null for SubTree remappings)
  std::string name;
  std::string text;                           ///< as the XML (or the port's default) wrote it
  std::string literal;                        ///< the XML text, when not a reference
  Blackboard::Entry* entry = nullptr;         ///< the referenced entry, when `{key}`
  std::string key;                            ///< the referenced key
  mutable std::optional<Value> parsed;        ///< the literal converted once to the port's type
};

/// The pre- and post-condition scripts of a node (`_skipIf`, `_post`, ...), when it has any.
struct NodeConditions {
  enum Pre { FailureIf, SuccessIf, SkipIf, While, PreCount };
  enum Post { OnHalted, OnFailure, OnSuccess, Always, PostCount };
  std::array<std::optional<Script>, PreCount> pre;
  std::array<std::optional<Script>, PostCount> post;
  static constexpr std::array<const char*, PreCount> kPreNames = {"_failureIf", "_successIf", "_skipIf", "_while"};
  static constexpr std::array<const char*, PostCount> kPostNames = {"_onHalted", "_onFailure", "_onSuccess", "_post"};
};

struct NodeConfig {
  Blackboard::Ptr blackboard;
  TreeContext* context = nullptr;
  const NodeManifest* manifest = nullptr;
  std::vector<PortBinding> ports;
  std::unique_ptr<NodeConditions> conditions;
  std::uint16_t uid = 0;
  std::string path;  ///< BT.CPP's full path: subtree instances and the node name
  std::vector<std::pair<std::string, std::string>> other_attributes;  ///< attributes that are no ports
};

/// A port read or write that did not work; converts to false.
struct PortError {
  std::string message;
};

template <class T>
class Expected {
 public:
  Expected(T v) : value_(std::move(v)) {}
  Expected(PortError e) : error_(std::move(e.message)) {}
  explicit operator bool() const { return value_.has_value(); }
  bool has_value() const { return value_.has_value(); }
  const T& value() const {
    if (!value_) throw Error(error_);
    return *value_;
  }
  const T& operator*() const { return value(); }
  const T* operator->() const { return &value(); }
  const std::string& error() const { return error_; }
  T value_or(T fallback) const { return value_ ? *value_ : std::move(fallback); }

 private:
  std::optional<T> value_;
  std::string error_;
};

class TreeNode {
 public:
  TreeNode(std::string name, NodeConfig config);
  virtual ~TreeNode();
  TreeNode(const TreeNode&) = delete;
  TreeNode& operator=(const TreeNode&) = delete;

  /// Ticks the node: pre-conditions, tick(), post-conditions, status change.
  NodeStatus executeTick();
  /// Stops a RUNNING node (halt() and the _onHalted script).
  void haltNode();
  /// Back to IDLE (told to observers).
  void resetStatus();

  virtual NodeKind kind() const = 0;
  NodeStatus status() const { return status_; }
  const std::string& name() const { return name_; }
  const std::string& registrationId() const { return registration_id_; }
  void setRegistrationId(std::string id) { registration_id_ = std::move(id); }
  std::uint16_t uid() const { return config_.uid; }
  const std::string& fullPath() const { return config_.path; }
  const NodeConfig& config() const { return config_; }
  NodeConfig& config() { return config_; }
  const std::vector<TreeNode*>& children() const { return children_; }

  /// The input port `port` as T: the literal converted, or the referenced entry's value.
  template <class T>
  Expected<T> getInput(std::string_view port) const;
  /// Writes an output port (a {key} reference); a literal output is an error.
  template <class T>
  Expected<bool> setOutput(std::string_view port, const T& value);
  /// The raw binding of a port, or null.
  const PortBinding* binding(std::string_view port) const;

  Time now() const { return config_.context ? config_.context->now() : Time{}; }

 protected:
  virtual NodeStatus tick() = 0;
  /// Called when a RUNNING node is halted; controls and decorators halt their children here.
  virtual void halt() {}
  void setStatus(NodeStatus s);
  /// Asks the tree to tick again without waiting (BT.CPP's emitWakeUpSignal).
  void emitWakeUpSignal() {
    if (config_.context) config_.context->wake_up = true;
  }
  ScriptContext scriptContext() const { return ScriptContext{config_.blackboard.get(), config_.context ? config_.context->enums : nullptr, now()}; }

  std::vector<TreeNode*> children_;

 private:
  friend class TreeBuilder;
  std::optional<NodeStatus> checkPreConditions();
  void runPostConditions(NodeStatus s);
  Expected<Value> inputValue(std::string_view port, const TypeRef& want) const;
  /// `as`: the C++ type written (null for a Value), which locks an entry without a strong type.
  Expected<bool> outputValue(std::string_view port, Value v, const TypeRef& as);

  std::string name_;
  std::string registration_id_;
  NodeConfig config_;
  NodeStatus status_ = NodeStatus::Idle;
};

template <class T>
Expected<T> TreeNode::getInput(std::string_view port) const {
  auto v = inputValue(port, typeOf<T>());
  if (!v) return PortError{v.error()};
  try {
    return valueAs<T>(*v);
  } catch (const ConversionError& e) {
    return PortError{"node [" + name_ + "] port [" + std::string(port) + "]: " + e.what()};
  }
}

template <class T>
Expected<bool> TreeNode::setOutput(std::string_view port, const T& value) {
  if constexpr (std::is_same_v<T, Value>) return outputValue(port, value, nullptr);
  else return outputValue(port, makeValue<T>(value), typeOf<T>());
}

}  // namespace brigade::bt
