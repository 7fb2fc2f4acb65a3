#pragma once
// Time as integer nanoseconds: simulated runs must be bit-for-bit repeatable, and sums of
// floating-point seconds are not.

#include <chrono>
#include <compare>
#include <cstdint>

namespace brigade {

using Duration = std::chrono::nanoseconds;

/// A point in time, in nanoseconds since the clock's epoch (simulation start, or the Unix epoch
/// for wall time).
struct Time {
  std::int64_t nanoseconds = 0;

  static constexpr Time fromSeconds(double s) {
    return Time{static_cast<std::int64_t>(s * 1e9 + (s >= 0 ? 0.5 : -0.5))};
  }
  static constexpr Time fromNanoseconds(std::int64_t ns) { return Time{ns}; }
  constexpr double seconds() const { return static_cast<double>(nanoseconds) * 1e-9; }

  constexpr auto operator<=>(const Time&) const = default;
  constexpr Time operator+(Duration d) const { return Time{nanoseconds + d.count()}; }
  constexpr Time operator-(Duration d) const { return Time{nanoseconds - d.count()}; }
  constexpr Duration operator-(Time other) const { return Duration{nanoseconds - other.nanoseconds}; }
  constexpr Time& operator+=(Duration d) {
    nanoseconds += d.count();
    return *this;
  }
};

constexpr Duration secondsToDuration(double s) {
  return Duration{static_cast<std::int64_t>(s * 1e9 + (s >= 0 ? 0.5 : -0.5))};
}
constexpr double toSeconds(Duration d) { return static_cast<double>(d.count()) * 1e-9; }

}  // namespace brigade
