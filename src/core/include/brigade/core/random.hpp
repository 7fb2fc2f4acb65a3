#pragma once
// Seeded randomness that does not depend on call order or thread count.
//
// A RandomStream is a key (derived from the scenario seed and a path of names such as
// "sim/lidar/m600_1"). Drawing is counter-based (Philox4x32-10): stream.at(i) gives the numbers
// for item i (a ray, a particle, a message) without touching any shared state, so a parallel loop
// over i produces the same values whatever the scheduling, and adding a component (a new child
// name) leaves every other stream unchanged.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace brigade {

/// Philox4x32 with 10 rounds (Salmon et al., SC'11): a bijection of a 128-bit counter under a
/// 64-bit key, used here as a stateless random function.
std::array<std::uint32_t, 4> philox4x32(std::array<std::uint32_t, 4> counter,
                                        std::array<std::uint32_t, 2> key);

/// A sequence of random numbers for one item of one stream. Cheap to create; not thread-shared.
class CounterRng {
 public:
  using result_type = std::uint32_t;
  CounterRng(std::array<std::uint32_t, 2> key, std::uint64_t item);

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return 0xffffffffu; }
  result_type operator()();

  std::uint64_t nextU64();
  /// Uniform in [0, 1), 53 random bits.
  double uniform();
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller; our own, because std::normal_distribution differs between
  /// standard libraries and would break cross-platform reproducibility).
  double normal();
  double normal(double mean, double stddev) { return mean + stddev * normal(); }
  /// Uniform integer in [0, n), unbiased (rejection).
  std::uint64_t below(std::uint64_t n);
  bool bernoulli(double p) { return uniform() < p; }

 private:
  void refill();
  std::array<std::uint32_t, 2> key_;
  std::array<std::uint32_t, 4> counter_;
  std::array<std::uint32_t, 4> block_{};
  int used_ = 4;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

class RandomStream {
 public:
  /// The root stream of a run.
  explicit RandomStream(std::uint64_t seed);

  /// A stream for a named part; the same (parent, name) always gives the same stream.
  RandomStream child(std::string_view name) const;
  /// A stream for a numbered part (robot 3, trial 12).
  RandomStream child(std::uint64_t index) const;

  /// The random numbers of item `item` of this stream. A component that draws sequentially
  /// simply keeps at(0): one item holds 2^64 blocks of four numbers.
  CounterRng at(std::uint64_t item) const { return CounterRng(key_, item); }

  std::uint64_t key() const { return (std::uint64_t{key_[0]} << 32) | key_[1]; }

 private:
  explicit RandomStream(std::array<std::uint32_t, 2> key) : key_(key) {}
  std::array<std::uint32_t, 2> key_;
};

/// Sensor noise for every element of a large batch (a LIDAR sweep, a thermal frame) at the price
/// of an index: one process-wide table of 2^16 standard normals, read for each batch from a
/// random offset with a random odd stride, so elements 0..65535 of a batch get distinct entries.
/// A Box-Muller draw per element would cost more than casting the rays.
class NormalTable {
 public:
  static constexpr std::size_t kSize = std::size_t{1} << 16;
  /// The shared table (built once, from a fixed key: the randomness is in the readers).
  static const NormalTable& shared();

  class Reader {
   public:
    float operator[](std::size_t i) const { return table_[(offset_ + i * stride_) & (kSize - 1)]; }

   private:
    friend class NormalTable;
    Reader(const float* table, std::size_t offset, std::size_t stride) : table_(table), offset_(offset), stride_(stride) {}
    const float* table_;
    std::size_t offset_, stride_;
  };
  /// A reader whose offset and stride come from `rng`.
  Reader reader(CounterRng& rng) const;

 private:
  NormalTable();
  std::array<float, kSize> values_;
};

}  // namespace brigade
