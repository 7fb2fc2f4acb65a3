#pragma once
// The Monte Carlo localizer's LIDAR likelihood: for every cell, exp(-d^2 / 2 sigma^2) of the true
// Euclidean distance d from its centre to the nearest occupied cell centre (amcl3d and mcl3d
// square an already squared distance and get exp(-d^4 / ..); we do not). Built once from the
// exact distance transform, stored quantised to 16 bits (1/65535 keeps the Gaussian's tail out
// to about 4.7 sigma, where 8 bits stop at 3.3 sigma) in 8 x 8 x 8 bricks, so that the points of
// one scan seen from nearby particles read a few cache lines instead of rows metres apart.
// Cached on disk under a header naming the map (a hash of its content), sigma and the format.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "brigade/core/huge_page_allocator.hpp"
#include "brigade/core/params.hpp"
#include "brigade/map/voxel_grid.hpp"

namespace brigade::map {

struct LikelihoodGridParams {
  /// The paper's sensor sigma is 0.02-0.05 m; keep it >= half a cell (distances are to centres).
  double sigma_m = 0.05;
  void visit(ParamVisitor& v) {
    v.value("sigma_m", sigma_m, "standard deviation of the point-to-map distance [m]", positive<double>());
  }
};

/// The true-distance Gaussian (ours), or amcl3d/mcl3d's exp(-(d^2)^2 / 2 sigma^2), kept only to
/// reproduce their filter as a baseline.
enum class LikelihoodModel : std::uint32_t { Gaussian = 0, Mcl3dSquaredTwice = 1 };

class LikelihoodGrid {
 public:
  static constexpr std::uint32_t kFormatVersion = 1;
  static constexpr int kBrickBits = 3;  ///< bricks of 8 x 8 x 8 cells (1 KiB of uint16)
  static constexpr int kBrick = 1 << kBrickBits;
  static constexpr double kScale = 65535.0;  ///< the stored value of likelihood 1
  /// Zeros after the last brick: the SIMD kernel sends points outside the grid there, and its
  /// 32-bit gathers may read one value past the index they need.
  static constexpr std::size_t kPadding = 16;

  LikelihoodGrid() = default;

  /// Builds from the occupied cells of `grid`. Throws brigade::Error when sigma is below half a
  /// cell or not finite, or the grid has no occupied cell (there is nothing to localize against).
  static LikelihoodGrid build(const VoxelGrid& grid, double sigma_m,
                              LikelihoodModel model = LikelihoodModel::Gaussian);

  /// Reads `cache_dir`/likelihood-<map hash>-<sigma>.bin when it matches this map, sigma and
  /// format exactly; otherwise builds and writes it there (atomically). An empty `cache_dir`
  /// means: build, no cache. `from_cache` (optional) tells which happened.
  static LikelihoodGrid loadOrBuild(const VoxelGrid& grid, double sigma_m,
                                    const std::filesystem::path& cache_dir,
                                    bool* from_cache = nullptr,
                                    LikelihoodModel model = LikelihoodModel::Gaussian);

  /// The cache file, or nothing when it is missing, truncated, of another format, another map or
  /// another sigma, or its payload checksum disagrees (never half-trusted).
  static std::optional<LikelihoodGrid> readCache(const std::filesystem::path& file,
                                                 std::uint64_t map_hash, double sigma_m,
                                                 LikelihoodModel model = LikelihoodModel::Gaussian);
  void writeCache(const std::filesystem::path& file) const;
  static std::filesystem::path cacheFile(const std::filesystem::path& cache_dir,
                                         std::uint64_t map_hash, double sigma_m,
                                         LikelihoodModel model = LikelihoodModel::Gaussian);

  const GridGeometry& geometry() const { return geometry_; }
  double sigma() const { return sigma_; }
  LikelihoodModel model() const { return model_; }
  std::uint64_t mapHash() const { return map_hash_; }
  bool empty() const { return values_.empty(); }

  /// The stored value (0..65535) of a cell inside the grid.
  std::uint16_t quantizedAt(const Eigen::Vector3i& c) const { return values_[brickIndex(c.x(), c.y(), c.z())]; }
  /// Likelihood in [0, 1] at a world point; 0 outside the grid (far from every mapped surface).
  double at(const Eigen::Vector3d& p) const {
    return lookup(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())) / kScale;
  }

  /// The inner loop of the filter: the stored value at a world point, 0 outside. Single precision
  /// (a 60 m arena keeps 4 micrometres) and no floor() call, so it vectorises around the load.
  std::uint16_t lookup(float x, float y, float z) const {
    const float fx = (x - origin_f_[0]) * inv_res_f_;
    const float fy = (y - origin_f_[1]) * inv_res_f_;
    const float fz = (z - origin_f_[2]) * inv_res_f_;
    if (!(fx >= 0.0f && fy >= 0.0f && fz >= 0.0f)) return 0;  // also rejects NaN
    const int ix = static_cast<int>(fx), iy = static_cast<int>(fy), iz = static_cast<int>(fz);
    if (ix >= geometry_.size.x() || iy >= geometry_.size.y() || iz >= geometry_.size.z()) return 0;
    return values_[brickIndex(ix, iy, iz)];
  }

  /// The localizer's kernel: for each of `n` yaw-only poses (cos, sin, translation), adds to
  /// sums[k] the stored values at the `m` points moved to that pose (0 outside the grid). Runs
  /// 8 poses at a time with AVX2 gathers when the CPU has them; the results are the same bit for
  /// bit (no fused multiply-add, the same operation order as lookup()).
  void accumulate(const float* px, const float* py, const float* pz, std::size_t m, const float* c, const float* s,
                  const float* tx, const float* ty, const float* tz, std::size_t n, std::uint32_t* sums) const;

  /// Storage index of cell (x, y, z): brick-major, then z, y, x inside the brick.
  std::size_t brickIndex(int x, int y, int z) const {
    const std::size_t brick =
        (static_cast<std::size_t>(z >> kBrickBits) * bricks_y_ + static_cast<std::size_t>(y >> kBrickBits)) * bricks_x_ +
        static_cast<std::size_t>(x >> kBrickBits);
    const int mask = kBrick - 1;
    return (brick << (3 * kBrickBits)) |
           static_cast<std::size_t>(((z & mask) << (2 * kBrickBits)) | ((y & mask) << kBrickBits) | (x & mask));
  }
  /// On transparent huge pages: the filter reads tens of megabytes at random, and with 4 KiB
  /// pages the TLB misses cost more than the cache misses.
  using Storage = std::vector<std::uint16_t, HugePageAllocator<std::uint16_t>>;
  const Storage& storage() const { return values_; }

 private:
  void setGeometry(const GridGeometry& g);

  GridGeometry geometry_;
  double sigma_ = 0;
  LikelihoodModel model_ = LikelihoodModel::Gaussian;
  std::uint64_t map_hash_ = 0;
  std::size_t bricks_x_ = 0, bricks_y_ = 0, bricks_z_ = 0;
  float origin_f_[3] = {0, 0, 0};
  float inv_res_f_ = 1;
  Storage values_;
};

/// A 64-bit hash of a grid's geometry and its occupied cells (what the likelihood depends on).
std::uint64_t occupancyHash(const VoxelGrid& grid);

}  // namespace brigade::map
