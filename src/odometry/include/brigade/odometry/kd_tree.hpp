#pragma once
// A static 3D KD-tree over a vector of points (nanoflann), with k-nearest queries.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace brigade::odometry {

class PointKdTree {
 public:
  PointKdTree();
  ~PointKdTree();
  PointKdTree(PointKdTree&&) noexcept;
  PointKdTree& operator=(PointKdTree&&) noexcept;

  /// Indexes `points` (copied); an empty set answers every query with nothing.
  void build(std::vector<Eigen::Vector3f> points);
  std::size_t size() const { return points_.size(); }
  const std::vector<Eigen::Vector3f>& points() const { return points_; }
  const Eigen::Vector3f& point(std::uint32_t i) const { return points_[i]; }

  /// The `k` nearest points, nearest first: writes up to k indices and squared distances and
  /// returns how many.
  std::size_t nearest(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* indices, float* sq_distances) const;

 private:
  struct Index;
  std::vector<Eigen::Vector3f> points_;
  std::unique_ptr<Index> index_;
};

}  // namespace brigade::odometry
