#include "brigade/core/clock.hpp"

#include <fmt/format.h>

#include "brigade/core/error.hpp"

namespace brigade {

void SimClock::set(Time t) {
  if (t < now_) {
    throw Error(fmt::format("simulated clock cannot go back from {} ns to {} ns", now_.nanoseconds,
                            t.nanoseconds));
  }
  now_ = t;
}

Time WallClock::now() const {
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  return Time{std::chrono::duration_cast<Duration>(since_epoch).count()};
}

}  // namespace brigade
