#include "brigade/core/log.hpp"

#include <mutex>
#include <string>

#include <spdlog/sinks/stdout_color_sinks.h>

#include "brigade/core/error.hpp"

namespace brigade {
namespace {
std::mutex& registryMutex() {
  static std::mutex m;
  return m;
}
spdlog::level::level_enum& currentLevel() {
  static spdlog::level::level_enum level = spdlog::level::info;
  return level;
}
}  // namespace

std::shared_ptr<spdlog::logger> logger(std::string_view component) {
  std::lock_guard lock(registryMutex());
  const std::string name(component);
  if (auto existing = spdlog::get(name)) return existing;
  auto created = spdlog::stderr_color_mt(name);
  created->set_level(currentLevel());
  created->set_pattern("[%n] %l: %v");
  return created;
}

void setLogLevel(std::string_view level) {
  const auto parsed = spdlog::level::from_str(std::string(level));
  if (parsed == spdlog::level::off && level != "off") {
    throw Error("unknown log level '" + std::string(level) +
                "' (allowed: trace, debug, info, warn, error, off)");
  }
  std::lock_guard lock(registryMutex());
  currentLevel() = parsed;
  spdlog::set_level(parsed);
}

}  // namespace brigade
