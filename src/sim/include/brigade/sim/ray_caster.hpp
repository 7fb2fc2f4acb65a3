#pragma once
// Ray casting against the world with Embree 3. Batches are cast in 16-ray packets over TBB; every
// ray's answer depends only on the ray, so results are identical whatever the thread count.

#include <limits>
#include <memory>
#include <span>

#include <Eigen/Core>

#include "brigade/sim/world.hpp"

namespace brigade::sim {

struct Ray {
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  Eigen::Vector3f direction = Eigen::Vector3f::UnitX();  ///< need not be unit length
  float t_min = 0.0f;
  float t_max = std::numeric_limits<float>::infinity();
};

struct RayHit {
  static constexpr std::uint32_t kNone = 0xffffffffu;
  float t = std::numeric_limits<float>::infinity();  ///< in units of |direction|
  std::uint32_t triangle = kNone;
  std::uint32_t surface = kNone;
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  ///< unit geometric normal, facing the ray
  bool hit() const { return triangle != kNone; }
};

class RayCaster {
 public:
  /// Builds the acceleration structure; the mesh must outlive nothing (it is copied into Embree).
  explicit RayCaster(const TriangleMesh& mesh);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  RayHit cast(const Ray& ray) const;
  /// Casts `rays` into `hits` (same size), in parallel.
  void cast(std::span<const Ray> rays, std::span<RayHit> hits) const;
  /// True when something lies strictly between `from` and `to`.
  bool occluded(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace brigade::sim
