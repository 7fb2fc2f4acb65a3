#include "brigade/core/angles.hpp"

#include <cmath>

#include <Eigen/SVD>

namespace brigade {

double wrapAngle(double radians) {
  double a = std::remainder(radians, 2.0 * kPi);  // in [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

double angleDifference(double to, double from) { return wrapAngle(to - from); }

RollPitchYaw rollPitchYawOf(const Eigen::Matrix3d& r) {
  RollPitchYaw out;
  const double sp = -r(2, 0);
  if (std::abs(sp) >= 1.0 - 1e-12) {
    out.pitch = std::copysign(kPi / 2.0, sp);
    out.roll = 0.0;
    out.yaw = std::atan2(-r(0, 1), r(1, 1));
  } else {
    out.pitch = std::asin(sp);
    out.roll = std::atan2(r(2, 1), r(2, 2));
    out.yaw = std::atan2(r(1, 0), r(0, 0));
  }
  return out;
}

Eigen::Matrix3d rotationFromRollPitchYaw(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

double yawOf(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); }

Pose3 makePose(double x, double y, double z, double roll, double pitch, double yaw) {
  Pose3 p = Pose3::Identity();
  p.linear() = rotationFromRollPitchYaw(roll, pitch, yaw);
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

Pose3 makePose(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation) {
  Pose3 p = Pose3::Identity();
  p.linear() = rotation.normalized().toRotationMatrix();
  p.translation() = translation;
  return p;
}

Pose3 interpolatePose(const Pose3& a, const Pose3& b, double s) {
  Pose3 p = Pose3::Identity();
  p.translation() = (1 - s) * a.translation() + s * b.translation();
  p.linear() = Eigen::Quaterniond(a.linear()).slerp(s, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  return p;
}

Pose3 yawOnly(const Pose3& pose) {
  Pose3 p = Pose3::Identity();
  p.linear() = Eigen::AngleAxisd(yawOf(pose), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = pose.translation();
  return p;
}

double circularMean(std::span<const double> angles, std::span<const double> weights) {
  double s = 0.0, c = 0.0;
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    s += w * std::sin(angles[i]);
    c += w * std::cos(angles[i]);
  }
  if (s == 0.0 && c == 0.0) return 0.0;
  return std::atan2(s, c);
}

Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) d(2, 2) = -1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

}  // namespace brigade
