#include "brigade/odometry/kd_tree.hpp"

#include <nanoflann.hpp>

namespace brigade::odometry {

namespace {
struct Adaptor {
  const std::vector<Eigen::Vector3f>* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t d) const { return (*points)[i][static_cast<int>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>, Adaptor, 3, std::uint32_t>;
}  // namespace

struct PointKdTree::Index {
  Adaptor adaptor;
  Tree tree;
  explicit Index(const std::vector<Eigen::Vector3f>* p)
      : adaptor{p}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {}
};

PointKdTree::PointKdTree() = default;
PointKdTree::~PointKdTree() = default;
PointKdTree::PointKdTree(PointKdTree&&) noexcept = default;
PointKdTree& PointKdTree::operator=(PointKdTree&&) noexcept = default;

void PointKdTree::build(std::vector<Eigen::Vector3f> points) {
  index_.reset();
  points_ = std::move(points);
  if (!points_.empty()) index_ = std::make_unique<Index>(&points_);
}

std::size_t PointKdTree::nearest(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* indices,
                                 float* sq_distances) const {
  if (!index_ || k == 0) return 0;
  nanoflann::KNNResultSet<float, std::uint32_t, std::size_t> result(k);
  result.init(indices, sq_distances);
  index_->tree.findNeighbors(result, query.data(), nanoflann::SearchParams());
  return result.size();
}

}  // namespace brigade::odometry
