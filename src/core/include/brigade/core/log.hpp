#pragma once
// Logging through spdlog: one named logger per component, all to stderr, so stdout stays free for
// the --json output that scripts read.

#include <memory>
#include <string_view>

#include <spdlog/spdlog.h>

namespace brigade {

/// The logger of a component ("io", "sim/lidar", ...), created on first use.
std::shared_ptr<spdlog::logger> logger(std::string_view component);

/// Sets the level of every logger: trace, debug, info, warn, error, off. Throws on other names.
void setLogLevel(std::string_view level);

}  // namespace brigade
