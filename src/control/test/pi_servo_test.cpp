// The position servo that holds a place against gusts.
#include "brigade/control/pi_servo.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace brigade::control {
namespace {

TEST(PiServo, TakesOutASteadyGustThatAProportionalServoLeavesAsAnOffset) {
  // x' = u + d with a steady push d (a slow gust): P leaves d / kp; PI takes it out.
  auto offset_after = [](double ki) {
    PiServo servo{1.5, ki, 1.0};
    double x = 0;
    const double d = 0.45, dt = 0.05;
    for (int i = 0; i < 400; ++i) x += (servo(Eigen::Vector3d(-x, 0, 0), dt).x() + d) * dt;
    return x;
  };
  EXPECT_NEAR(offset_after(0.0), 0.45 / 1.5, 0.01);
  EXPECT_LT(std::abs(offset_after(0.75)), 0.01);
}

TEST(PiServo, TheIntegralNeverAsksForMoreThanTheLimitAndAStallDoesNotWindItUp) {
  PiServo servo{1.0, 2.0, 0.5};
  for (int i = 0; i < 100; ++i) servo(Eigen::Vector3d(10, 0, 0), 0.1);
  EXPECT_LE(servo.ki * servo.integral.x(), servo.limit + 1e-12);
  EXPECT_DOUBLE_EQ(servo(Eigen::Vector3d(10, 0, 0), 0.1).x(), 0.5);
  PiServo stalled{1.0, 0.1, 5.0};
  stalled(Eigen::Vector3d(1, 0, 0), 30.0);  // a caller that stalled 30 s integrates 0.5 s at most
  EXPECT_NEAR(stalled.integral.x(), 0.5, 1e-12);
}

}  // namespace
}  // namespace brigade::control
