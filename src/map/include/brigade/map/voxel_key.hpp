#pragma once
// A voxel's integer coordinates packed in 64 bits (21 bits each, +-1M voxels per axis): the key
// of the hash maps that keep one point or one centroid per voxel.

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

namespace brigade::map {

/// `inverse_voxel` is 1 / voxel size, in the precision the caller scales in.
template <class Scalar>
std::uint64_t voxelKey(const Eigen::Vector3f& p, Scalar inverse_voxel) {
  auto axis = [&](float v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inverse_voxel)) + (1 << 20)) & 0x1fffff;
  };
  return axis(p.x()) | (axis(p.y()) << 21) | (axis(p.z()) << 42);
}

}  // namespace brigade::map
