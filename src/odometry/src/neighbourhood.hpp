#pragma once
// The shape of a few points (centroid and principal axes): lines, planes and normals all ask it.

#include <cstddef>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace brigade::odometry {

struct Neighbourhood {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  ///< ascending
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();     ///< columns, matching the eigenvalues
};

template <class Point>
Neighbourhood principalAxes(const Point* points, std::size_t n) {
  Neighbourhood out;
  for (std::size_t i = 0; i < n; ++i) out.mean += points[i].template cast<double>();
  out.mean /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d e = points[i].template cast<double>() - out.mean;
    cov += e * e.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);
  out.eigenvalues = es.eigenvalues();
  out.axes = es.eigenvectors();
  return out;
}

}  // namespace brigade::odometry
