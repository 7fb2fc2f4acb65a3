#pragma once
// Ports: what a node type reads and writes, declared once with its type, default and description
// (the TreeNodesModel Groot2 shows), and a node type's manifest.

#include <string>
#include <vector>

#include "brigade/bt/status.hpp"
#include "brigade/bt/value.hpp"

namespace brigade::bt {

enum class PortDirection : std::uint8_t { Input, Output, InOut };

struct PortInfo {
  std::string name;
  PortDirection direction = PortDirection::Input;
  TypeRef type = anyType();
  std::string default_value;  ///< a literal or a {blackboard} reference
  bool has_default = false;
  std::string description;
  /// Tree creation fails when a required input has neither an attribute nor a default
  /// (BT.CPP only fails when the node reads it).
  bool required = false;
};

/// `p` marked required.
inline PortInfo required(PortInfo p) {
  p.required = true;
  return p;
}

using PortsList = std::vector<PortInfo>;

template <class T = Value>
PortInfo InputPort(std::string name, std::string description = {}) {
  return PortInfo{std::move(name), PortDirection::Input, typeOf<T>(), {}, false, std::move(description)};
}
/// An input with a default, given as the literal the XML would carry ("1", "{key}").
template <class T = Value>
PortInfo InputPort(std::string name, std::string default_value, std::string description) {
  return PortInfo{std::move(name), PortDirection::Input, typeOf<T>(), std::move(default_value), true, std::move(description)};
}
template <class T = Value>
PortInfo OutputPort(std::string name, std::string description = {}) {
  return PortInfo{std::move(name), PortDirection::Output, typeOf<T>(), {}, false, std::move(description)};
}
template <class T = Value>
PortInfo BidirectionalPort(std::string name, std::string description = {}) {
  return PortInfo{std::move(name), PortDirection::InOut, typeOf<T>(), {}, false, std::move(description)};
}

/// What the factory knows of a node type.
struct NodeManifest {
  NodeKind kind = NodeKind::Undefined;
  std::string id;
  PortsList ports;
  std::string description;
  bool builtin = false;  ///< one of BT.CPP's own nodes (left out of an exported model)

  const PortInfo* port(std::string_view name) const {
    for (const auto& p : ports)
      if (p.name == name) return &p;
    return nullptr;
  }
};

/// BT.CPP's rule for port names: a letter first, no characters that break XML or paths, and
/// not one of the reserved attributes (name, ID, _autoremap, the pre/post conditions).
bool isAllowedPortName(std::string_view name);
bool isReservedAttribute(std::string_view name);
/// Why BT.CPP 4.10 refuses `name` as a node type, tree or SubTree ID (empty, the reserved
/// `Root` or `root`, a space, period or other character that breaks XML or paths), or "".
std::string modelNameError(std::string_view name);
/// Why BT.CPP 4.10 refuses `name` as a port of a SubTree model (empty, a digit first, a
/// forbidden character, a reserved attribute such as `name`, `ID` or `_skipIf`), or "".
std::string portNameError(std::string_view name);
/// "{key}" -> "key"; nullopt when `value` is not a blackboard reference. "{=}" means the port's
/// own name.
std::optional<std::string_view> blackboardKey(std::string_view value, std::string_view port_name);

}  // namespace brigade::bt
