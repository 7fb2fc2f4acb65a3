#include "brigade/map/likelihood_grid.hpp"

#include <bit>
#include <climits>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "brigade/core/error.hpp"
#include "brigade/core/log.hpp"
#include "brigade/io/files.hpp"
#include "brigade/map/distance_field.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define BRIGADE_HAVE_AVX2_KERNEL 1
#endif

namespace brigade::map {
namespace {

constexpr char kMagic[8] = {'B', 'R', 'G', 'L', 'I', 'K', 'E', '\0'};

// FNV-1a over 64-bit words: fast enough for tens of millions of cells, and only used to tell
// maps apart, never for security.
struct Hasher {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void word(std::uint64_t w) {
    h ^= w;
    h *= 0x100000001b3ull;
    h ^= h >> 29;
  }
  void real(double v) { word(std::bit_cast<std::uint64_t>(v)); }
};

std::uint64_t payloadHash(const LikelihoodGrid::Storage& values) {
  Hasher h;
  std::size_t i = 0;
  for (; i + 4 <= values.size(); i += 4) {
    std::uint64_t w;
    std::memcpy(&w, values.data() + i, sizeof w);
    h.word(w);
  }
  for (; i < values.size(); ++i) h.word(values[i]);
  h.word(values.size());
  return h.h;
}

// The fixed-size header of a cache file, written and compared field by field.
struct CacheHeader {
  char magic[8];
  std::uint32_t version;
  std::uint32_t brick_bits;
  std::uint64_t map_hash;
  double sigma_m;
  double origin[3];
  double resolution;
  std::int32_t size[3];
  std::uint32_t model;
  std::uint64_t value_count;
  std::uint64_t payload_hash;
};
static_assert(std::is_trivially_copyable_v<CacheHeader>);

}  // namespace

std::uint64_t occupancyHash(const VoxelGrid& grid) {
  const auto& g = grid.geometry();
  Hasher h;
  for (int i = 0; i < 3; ++i) h.real(g.origin[i]);
  h.real(g.resolution);
  for (int i = 0; i < 3; ++i) h.word(static_cast<std::uint64_t>(g.size[i]));
  // One bit per cell, packed 64 at a time.
  const auto& cells = grid.cells();
  std::uint64_t bits = 0;
  int n = 0;
  for (const CellState s : cells) {
    bits = (bits << 1) | (s == CellState::Occupied ? 1u : 0u);
    if (++n == 64) {
      h.word(bits);
      bits = 0;
      n = 0;
    }
  }
  h.word(bits);
  h.word(cells.size());
  return h.h;
}

void LikelihoodGrid::setGeometry(const GridGeometry& g) {
  geometry_ = g;
  bricks_x_ = static_cast<std::size_t>((g.size.x() + kBrick - 1) >> kBrickBits);
  bricks_y_ = static_cast<std::size_t>((g.size.y() + kBrick - 1) >> kBrickBits);
  bricks_z_ = static_cast<std::size_t>((g.size.z() + kBrick - 1) >> kBrickBits);
  for (int i = 0; i < 3; ++i) origin_f_[i] = static_cast<float>(g.origin[i]);
  inv_res_f_ = static_cast<float>(1.0 / g.resolution);
}

LikelihoodGrid LikelihoodGrid::build(const VoxelGrid& grid, double sigma_m, LikelihoodModel model) {
  const auto& g = grid.geometry();
  if (g.cellCount() == 0 || grid.count(CellState::Occupied) == 0) {
    throw Error("likelihood grid: the map has no occupied cell, there is nothing to localize against");
  }
  if (!std::isfinite(sigma_m) || sigma_m < 0.5 * g.resolution - 1e-12) {
    throw Error(fmt::format("likelihood grid: sigma {} m is below half a map cell ({} m): distances are to "
                            "cell centres, so a smaller sigma only adds quantisation noise",
                            sigma_m, 0.5 * g.resolution));
  }
  const DistanceField field = computeDistanceField(grid);
  LikelihoodGrid out;
  out.setGeometry(g);
  out.sigma_ = sigma_m;
  out.model_ = model;
  out.map_hash_ = occupancyHash(grid);
  out.values_.assign((out.bricks_x_ * out.bricks_y_ * out.bricks_z_ << (3 * kBrickBits)) + kPadding, 0);
  const double k = -0.5 / (sigma_m * sigma_m);
  for (int z = 0; z < g.size.z(); ++z) {
    for (int y = 0; y < g.size.y(); ++y) {
      for (int x = 0; x < g.size.x(); ++x) {
        const double d = field.at({x, y, z});
        const double d2 = model == LikelihoodModel::Gaussian ? d * d : d * d * d * d;
        const double v = std::exp(k * d2);  // exp(-inf) = 0 for an unreachable cell
        out.values_[out.brickIndex(x, y, z)] = static_cast<std::uint16_t>(std::lround(v * kScale));
      }
    }
  }
  return out;
}

std::filesystem::path LikelihoodGrid::cacheFile(const std::filesystem::path& cache_dir, std::uint64_t map_hash,
                                                double sigma_m, LikelihoodModel model) {
  return cache_dir / fmt::format("likelihood-{:016x}-{:016x}-{}.bin", map_hash, std::bit_cast<std::uint64_t>(sigma_m),
                                 static_cast<std::uint32_t>(model));
}

void LikelihoodGrid::writeCache(const std::filesystem::path& file) const {
  CacheHeader h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.version = kFormatVersion;
  h.brick_bits = kBrickBits;
  h.map_hash = map_hash_;
  h.sigma_m = sigma_;
  h.model = static_cast<std::uint32_t>(model_);
  for (int i = 0; i < 3; ++i) {
    h.origin[i] = geometry_.origin[i];
    h.size[i] = geometry_.size[i];
  }
  h.resolution = geometry_.resolution;
  h.value_count = values_.size();
  h.payload_hash = payloadHash(values_);
  std::string bytes(sizeof h + values_.size() * sizeof(std::uint16_t), '\0');
  std::memcpy(bytes.data(), &h, sizeof h);
  std::memcpy(bytes.data() + sizeof h, values_.data(), values_.size() * sizeof(std::uint16_t));
  std::filesystem::create_directories(file.parent_path());
  io::writeFileAtomically(file, bytes);
}

std::optional<LikelihoodGrid> LikelihoodGrid::readCache(const std::filesystem::path& file, std::uint64_t map_hash,
                                                        double sigma_m, LikelihoodModel model) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  CacheHeader h{};
  if (!in.read(reinterpret_cast<char*>(&h), sizeof h)) return std::nullopt;
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0 || h.version != kFormatVersion ||
      h.brick_bits != static_cast<std::uint32_t>(kBrickBits) || h.map_hash != map_hash ||
      std::bit_cast<std::uint64_t>(h.sigma_m) != std::bit_cast<std::uint64_t>(sigma_m) ||
      h.model != static_cast<std::uint32_t>(model)) {
    return std::nullopt;
  }
  GridGeometry g;
  for (int i = 0; i < 3; ++i) {
    g.origin[i] = h.origin[i];
    if (h.size[i] <= 0) return std::nullopt;
    g.size[i] = h.size[i];
  }
  g.resolution = h.resolution;
  if (!(g.resolution > 0)) return std::nullopt;
  LikelihoodGrid out;
  out.setGeometry(g);
  const std::size_t expected = (out.bricks_x_ * out.bricks_y_ * out.bricks_z_ << (3 * kBrickBits)) + kPadding;
  if (h.value_count != expected) return std::nullopt;
  out.values_.resize(expected);
  if (!in.read(reinterpret_cast<char*>(out.values_.data()), static_cast<std::streamsize>(expected * sizeof(std::uint16_t))))
    return std::nullopt;
  if (in.peek() != std::char_traits<char>::eof()) return std::nullopt;  // trailing bytes: not ours
  if (payloadHash(out.values_) != h.payload_hash) return std::nullopt;
  for (std::size_t i = expected - kPadding; i < expected; ++i) {
    if (out.values_[i] != 0) return std::nullopt;
  }
  out.sigma_ = sigma_m;
  out.model_ = model;
  out.map_hash_ = map_hash;
  return out;
}

LikelihoodGrid LikelihoodGrid::loadOrBuild(const VoxelGrid& grid, double sigma_m,
                                           const std::filesystem::path& cache_dir, bool* from_cache,
                                           LikelihoodModel model) {
  if (from_cache) *from_cache = false;
  if (cache_dir.empty()) return build(grid, sigma_m, model);
  const std::uint64_t hash = occupancyHash(grid);
  const auto file = cacheFile(cache_dir, hash, sigma_m, model);
  if (auto cached = readCache(file, hash, sigma_m, model)) {
    // The hash covers the geometry too, but compare it anyway: a collision must not pass.
    const auto& a = cached->geometry();
    const auto& b = grid.geometry();
    if (a.origin == b.origin && a.resolution == b.resolution && a.size == b.size) {
      if (from_cache) *from_cache = true;
      return std::move(*cached);
    }
  }
  LikelihoodGrid built = build(grid, sigma_m, model);
  try {
    built.writeCache(file);
  } catch (const std::exception& e) {
    // A read-only cache folder costs the rebuild time next run, never the result.
    logger("map")->warn("likelihood grid: cannot write cache {}: {}", file.string(), e.what());
  }
  return built;
}

namespace {

void accumulateScalar(const LikelihoodGrid& g, const float* px, const float* py, const float* pz, std::size_t m,
                      const float* c, const float* s, const float* tx, const float* ty, const float* tz,
                      std::size_t n, std::uint32_t* sums) {
  for (std::size_t j = 0; j < m; ++j) {
    const float vx = px[j], vy = py[j], vz = pz[j];
    for (std::size_t k = 0; k < n; ++k) {
      sums[k] += g.lookup(c[k] * vx - s[k] * vy + tx[k], s[k] * vx + c[k] * vy + ty[k], vz + tz[k]);
    }
  }
}

#ifdef BRIGADE_HAVE_AVX2_KERNEL
struct KernelGeometry {
  float origin[3];
  float inv_res;
  float size[3];
  int bricks_x, bricks_y;
  int sentinel;  // index of a padding zero
};

__attribute__((target("avx2"))) void accumulateAvx2(const KernelGeometry& kg, const std::uint16_t* values,
                                                    const float* px, const float* py, const float* pz,
                                                    std::size_t m, const float* c, const float* s, const float* tx,
                                                    const float* ty, const float* tz, std::size_t n,
                                                    std::uint32_t* sums) {
  const __m256 ox = _mm256_set1_ps(kg.origin[0]), oy = _mm256_set1_ps(kg.origin[1]), oz = _mm256_set1_ps(kg.origin[2]);
  const __m256 inv = _mm256_set1_ps(kg.inv_res), zero = _mm256_setzero_ps();
  const __m256 sx = _mm256_set1_ps(kg.size[0]), sy = _mm256_set1_ps(kg.size[1]), sz = _mm256_set1_ps(kg.size[2]);
  const __m256i bx = _mm256_set1_epi32(kg.bricks_x), by = _mm256_set1_epi32(kg.bricks_y);
  const __m256i seven = _mm256_set1_epi32(7), low16 = _mm256_set1_epi32(0xffff), sentinel = _mm256_set1_epi32(kg.sentinel);
  for (std::size_t k0 = 0; k0 < n; k0 += 8) {
    const __m256 vc = _mm256_loadu_ps(c + k0), vs = _mm256_loadu_ps(s + k0);
    const __m256 vtx = _mm256_loadu_ps(tx + k0), vty = _mm256_loadu_ps(ty + k0), vtz = _mm256_loadu_ps(tz + k0);
    __m256i acc = _mm256_setzero_si256();
    for (std::size_t j = 0; j < m; ++j) {
      const __m256 vx = _mm256_set1_ps(px[j]), vy = _mm256_set1_ps(py[j]), vz = _mm256_set1_ps(pz[j]);
      // Same operations, same order as lookup(): ((c x - s y) + tx - origin) * inv.
      const __m256 wx = _mm256_add_ps(_mm256_sub_ps(_mm256_mul_ps(vc, vx), _mm256_mul_ps(vs, vy)), vtx);
      const __m256 wy = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(vs, vx), _mm256_mul_ps(vc, vy)), vty);
      const __m256 wz = _mm256_add_ps(vz, vtz);
      const __m256 fx = _mm256_mul_ps(_mm256_sub_ps(wx, ox), inv);
      const __m256 fy = _mm256_mul_ps(_mm256_sub_ps(wy, oy), inv);
      const __m256 fz = _mm256_mul_ps(_mm256_sub_ps(wz, oz), inv);
      const __m256i ix = _mm256_cvttps_epi32(fx), iy = _mm256_cvttps_epi32(fy), iz = _mm256_cvttps_epi32(fz);
      // Inside: f >= 0 (ordered: NaN fails) and the truncated cell below the size.
      __m256 in = _mm256_and_ps(_mm256_cmp_ps(fx, zero, _CMP_GE_OQ), _mm256_cmp_ps(fy, zero, _CMP_GE_OQ));
      in = _mm256_and_ps(in, _mm256_cmp_ps(fz, zero, _CMP_GE_OQ));
      in = _mm256_and_ps(in, _mm256_cmp_ps(_mm256_cvtepi32_ps(ix), sx, _CMP_LT_OQ));
      in = _mm256_and_ps(in, _mm256_cmp_ps(_mm256_cvtepi32_ps(iy), sy, _CMP_LT_OQ));
      in = _mm256_and_ps(in, _mm256_cmp_ps(_mm256_cvtepi32_ps(iz), sz, _CMP_LT_OQ));
      const __m256i brick = _mm256_add_epi32(
          _mm256_mullo_epi32(_mm256_add_epi32(_mm256_mullo_epi32(_mm256_srai_epi32(iz, 3), by), _mm256_srai_epi32(iy, 3)), bx),
          _mm256_srai_epi32(ix, 3));
      const __m256i local = _mm256_or_si256(
          _mm256_or_si256(_mm256_slli_epi32(_mm256_and_si256(iz, seven), 6), _mm256_slli_epi32(_mm256_and_si256(iy, seven), 3)),
          _mm256_and_si256(ix, seven));
      __m256i idx = _mm256_or_si256(_mm256_slli_epi32(brick, 9), local);
      idx = _mm256_blendv_epi8(sentinel, idx, _mm256_castps_si256(in));
      const __m256i v = _mm256_and_si256(
          _mm256_i32gather_epi32(reinterpret_cast<const int*>(values), idx, 2), low16);
      acc = _mm256_add_epi32(acc, v);
    }
    alignas(32) std::uint32_t out[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(out), acc);
    for (std::size_t k = 0; k < 8 && k0 + k < n; ++k) sums[k0 + k] += out[k];
  }
}

bool cpuHasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif

}  // namespace

void LikelihoodGrid::accumulate(const float* px, const float* py, const float* pz, std::size_t m, const float* c,
                                const float* s, const float* tx, const float* ty, const float* tz, std::size_t n,
                                std::uint32_t* sums) const {
#ifdef BRIGADE_HAVE_AVX2_KERNEL
  // 32-bit indices (and lanes: pose arrays are read 8 at a time, so pad them to a multiple of 8).
  if (cpuHasAvx2() && values_.size() < static_cast<std::size_t>(INT_MAX) && n % 8 == 0) {
    KernelGeometry kg{};
    for (int i = 0; i < 3; ++i) {
      kg.origin[i] = origin_f_[i];
      kg.size[i] = static_cast<float>(geometry_.size[i]);
    }
    kg.inv_res = inv_res_f_;
    kg.bricks_x = static_cast<int>(bricks_x_);
    kg.bricks_y = static_cast<int>(bricks_y_);
    kg.sentinel = static_cast<int>(values_.size() - kPadding);
    accumulateAvx2(kg, values_.data(), px, py, pz, m, c, s, tx, ty, tz, n, sums);
    return;
  }
#endif
  accumulateScalar(*this, px, py, pz, m, c, s, tx, ty, tz, n, sums);
}

}  // namespace brigade::map
