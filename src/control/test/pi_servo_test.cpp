// The position servo that holds a place against gusts.
#include "brigade/control/pi_servo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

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

TEST(PiServo, DampingOnTheVelocityKeepsAHighGainFromOvershootingBehindTheAutopilotsLag) {
  // The autopilot's velocity loop lags 0.4 s; the servo runs at 10 Hz on a pose 0.1 s old. From
  // 0.5 m off the line, at 4 1/s with the integral: undamped it swings 0.45 m past (as far again
  // into a 2 m window's other jamb), damped by 1 (m/s per m/s of drift) less than half that.
  auto overshoot = [](double kd) {
    PiServo servo{4.0, 2.0, 2.0, kd};
    const double dt = 0.01, tau = 0.4;
    double x = 0.5, v = 0, command = 0, worst = 0;
    std::vector<std::pair<double, double>> seen;  // (x, v) as the servo sees them, 0.1 s late
    for (int i = 0; i < 1000; ++i) {
      seen.emplace_back(x, v);
      if (i % 10 == 0) {
        const auto [xs, vs] = seen[seen.size() > 10 ? seen.size() - 11 : 0];
        command = servo(Eigen::Vector3d(-xs, 0, 0), 0.1, Eigen::Vector3d(vs, 0, 0)).x();
      }
      v += (command - v) * (1 - std::exp(-dt / tau));
      x += v * dt;
      worst = std::min(worst, x);
    }
    return -worst;
  };
  EXPECT_GT(overshoot(0.0), 0.4);
  EXPECT_LT(overshoot(1.0), 0.2);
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
