#include <gtest/gtest.h>

#include "brigade/core/clock.hpp"
#include "brigade/core/error.hpp"

namespace brigade {
namespace {

TEST(Clock, SimClockOnlyMovesForward) {
  SimClock clock(Time::fromSeconds(1.0));
  clock.advance(std::chrono::milliseconds(250));
  EXPECT_EQ(clock.now().nanoseconds, 1'250'000'000);
  EXPECT_THROW(clock.set(Time::fromSeconds(1.0)), Error);
}

TEST(Clock, InterfaceHidesTheKind) {
  SimClock sim;
  WallClock wall;
  const Clock* clocks[] = {&sim, &wall};
  EXPECT_EQ(clocks[0]->now().nanoseconds, 0);
  EXPECT_GT(clocks[1]->now().seconds(), 1.6e9);  // after 2020
}

TEST(Time, SecondsConvertWithRounding) {
  EXPECT_EQ(Time::fromSeconds(0.1).nanoseconds, 100'000'000);
  EXPECT_EQ(secondsToDuration(-0.5).count(), -500'000'000);
  EXPECT_DOUBLE_EQ((Time::fromSeconds(2.5) - Time::fromSeconds(1.0)).count() * 1e-9, 1.5);
}

}  // namespace
}  // namespace brigade
