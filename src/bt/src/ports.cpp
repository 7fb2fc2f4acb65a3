#include "brigade/bt/ports.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "brigade/bt/tree_node.hpp"

namespace brigade::bt {

bool isReservedAttribute(std::string_view name) {
  for (const char* n : NodeConditions::kPreNames)
    if (name == n) return true;
  for (const char* n : NodeConditions::kPostNames)
    if (name == n) return true;
  return name == "name" || name == "ID" || name == "_autoremap";
}

namespace {
/// The first character BT.CPP forbids in names (controls and what breaks XML or paths), or
/// nullopt; UTF-8 sequences are allowed.
std::optional<char> forbiddenChar(std::string_view name) {
  static constexpr std::string_view kForbidden = " \t\n\r<>&\"'/\\:*?|.";
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x80) continue;
    if (u < 32 || u == 127 || kForbidden.find(c) != std::string_view::npos) return c;
  }
  return std::nullopt;
}
std::string describeChar(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u < 32 || u == 127) return fmt::format("control character (ASCII {})", static_cast<int>(u));
  return c == ' ' ? std::string("' ' (a space)") : fmt::format("'{}'", c);
}
}  // namespace

bool isAllowedPortName(std::string_view name) {
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name.front()))) return false;
  return !forbiddenChar(name) && !isReservedAttribute(name);
}

std::string modelNameError(std::string_view name) {
  if (name.empty()) return "a node type or tree name cannot be empty";
  if (name == "Root" || name == "root") return "'Root' is a reserved name and cannot be used as a node type or tree ID";
  if (auto c = forbiddenChar(name)) return fmt::format("the name '{}' contains the forbidden character {}", name, describeChar(*c));
  return {};
}

std::string portNameError(std::string_view name) {
  if (name.empty()) return "a port name cannot be empty";
  if (std::isdigit(static_cast<unsigned char>(name.front()))) return fmt::format("the port name '{}' cannot start with a digit", name);
  if (auto c = forbiddenChar(name)) return fmt::format("the port name '{}' contains the forbidden character {}", name, describeChar(*c));
  if (isReservedAttribute(name)) return fmt::format("the port name '{}' is a reserved attribute name", name);
  return {};
}

std::optional<std::string_view> blackboardKey(std::string_view value, std::string_view port_name) {
  while (!value.empty() && value.front() == ' ') value.remove_prefix(1);
  while (!value.empty() && value.back() == ' ') value.remove_suffix(1);
  if (value == "{=}") return port_name;
  if (value.size() < 3 || value.front() != '{' || value.back() != '}') return std::nullopt;
  return value.substr(1, value.size() - 2);
}

}  // namespace brigade::bt
