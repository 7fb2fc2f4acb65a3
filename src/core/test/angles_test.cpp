#include <cmath>

#include <gtest/gtest.h>

#include "brigade/core/angles.hpp"

namespace brigade {
namespace {

TEST(Angles, WrapStaysInHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapAngle(-kPi), kPi);
  EXPECT_NEAR(wrapAngle(3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(wrapAngle(-7.0), -7.0 + 2 * kPi, 1e-12);
  EXPECT_NEAR(angleDifference(-3.0, 3.0), 2 * kPi - 6.0, 1e-12);
}

TEST(Angles, RollPitchYawRoundTrip) {
  for (double r : {-1.0, 0.0, 0.4})
    for (double p : {-1.2, 0.0, 0.7})
      for (double y : {-3.0, 0.0, 2.5}) {
        const auto rpy = rollPitchYawOf(rotationFromRollPitchYaw(r, p, y));
        EXPECT_NEAR(rpy.roll, r, 1e-12);
        EXPECT_NEAR(rpy.pitch, p, 1e-12);
        EXPECT_NEAR(rpy.yaw, y, 1e-12);
      }
}

TEST(Angles, YawOnlyKeepsHeadingAndPosition) {
  const Pose3 p = makePose(1, 2, 3, 0.3, -0.2, 1.1);
  const Pose3 q = yawOnly(p);
  EXPECT_NEAR(yawOf(q), yawOf(p), 1e-12);
  EXPECT_TRUE(q.translation().isApprox(p.translation()));
  EXPECT_NEAR(rollPitchYawOf(q.linear()).roll, 0.0, 1e-12);
}

TEST(Angles, CircularMeanAcrossTheSeam) {
  const double a[] = {kPi - 0.1, -kPi + 0.1};
  EXPECT_NEAR(std::abs(circularMean(a)), kPi, 1e-12);
  const double b[] = {0.0, 1.0};
  const double w[] = {3.0, 1.0};
  EXPECT_NEAR(circularMean(b, w), std::atan2(std::sin(1.0), 3 + std::cos(1.0)), 1e-12);
}

TEST(Angles, NearestRotationIsOrthonormal) {
  Eigen::Matrix3d m = rotationFromRollPitchYaw(0.1, 0.2, 0.3);
  m(0, 1) += 1e-4;
  const Eigen::Matrix3d r = nearestRotation(m);
  EXPECT_TRUE((r * r.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
}

}  // namespace
}  // namespace brigade
