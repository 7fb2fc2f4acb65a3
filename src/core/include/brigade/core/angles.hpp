#pragma once
// Poses and angles. Frames follow REP 103 (x forward, y left, z up); Euler angles are the
// aerospace Z-Y-X sequence: R = Rz(yaw) * Ry(pitch) * Rx(roll).

#include <span>

#include <Eigen/Geometry>

namespace brigade {

using Pose3 = Eigen::Isometry3d;

inline constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to (-pi, pi].
double wrapAngle(double radians);

/// Shortest signed rotation from `from` to `to`, in (-pi, pi].
double angleDifference(double to, double from);

struct RollPitchYaw {
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;
};

/// Z-Y-X Euler angles of a rotation; at pitch = +-pi/2 roll is set to 0 and yaw takes it all.
RollPitchYaw rollPitchYawOf(const Eigen::Matrix3d& rotation);
Eigen::Matrix3d rotationFromRollPitchYaw(double roll, double pitch, double yaw);

/// Heading of a rotation: the angle of its x axis projected on the horizontal plane.
double yawOf(const Eigen::Matrix3d& rotation);
inline double yawOf(const Pose3& pose) { return yawOf(pose.linear()); }

Pose3 makePose(double x, double y, double z, double roll = 0.0, double pitch = 0.0,
               double yaw = 0.0);
Pose3 makePose(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation);

/// The pose with roll and pitch removed (same position and yaw), as a 4-DoF localizer sees it.
Pose3 yawOnly(const Pose3& pose);

/// The pose a share `s` (0..1) of the way from `a` to `b`: linear in position, slerp in rotation.
Pose3 interpolatePose(const Pose3& a, const Pose3& b, double s);

/// Weighted mean of angles on the circle (atan2 of the mean sine and cosine); weights may be
/// empty (equal weights). Returns 0 when the angles cancel out exactly.
double circularMean(std::span<const double> angles, std::span<const double> weights = {});

/// Orthonormalises a nearly orthonormal 3x3 matrix (nearest rotation, via SVD with det = +1).
Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& m);

}  // namespace brigade
