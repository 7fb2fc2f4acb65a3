#include "brigade/bt/ports.hpp"

#include <algorithm>
#include <cctype>

#include "brigade/bt/tree_node.hpp"

namespace brigade::bt {

bool isReservedAttribute(std::string_view name) {
  for (const char* n : NodeConditions::kPreNames)
    if (name == n) return true;
  for (const char* n : NodeConditions::kPostNames)
    if (name == n) return true;
  return name == "name" || name == "ID" || name == "_autoremap";
}

bool isAllowedPortName(std::string_view name) {
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name.front()))) return false;
  static constexpr std::string_view kForbidden = " \t\n\r<>&\"'/\\:*?|.";
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x80) continue;  // UTF-8
    if (u < 32 || u == 127 || kForbidden.find(c) != std::string_view::npos) return false;
  }
  return !isReservedAttribute(name);
}

std::optional<std::string_view> blackboardKey(std::string_view value, std::string_view port_name) {
  while (!value.empty() && value.front() == ' ') value.remove_prefix(1);
  while (!value.empty() && value.back() == ' ') value.remove_suffix(1);
  if (value == "{=}") return port_name;
  if (value.size() < 3 || value.front() != '{' || value.back() != '}') return std::nullopt;
  return value.substr(1, value.size() - 2);
}

}  // namespace brigade::bt
