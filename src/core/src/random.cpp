#include "brigade/core/random.hpp"

#include <cmath>

namespace brigade {
namespace {

constexpr std::uint32_t kPhiloxM0 = 0xD2511F53u;
constexpr std::uint32_t kPhiloxM1 = 0xCD9E8D57u;
constexpr std::uint32_t kPhiloxW0 = 0x9E3779B9u;
constexpr std::uint32_t kPhiloxW1 = 0xBB67AE85u;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::array<std::uint32_t, 2> splitKey(std::uint64_t k) {
  return {static_cast<std::uint32_t>(k >> 32), static_cast<std::uint32_t>(k)};
}

std::uint64_t joinKey(std::array<std::uint32_t, 2> k) {
  return (std::uint64_t{k[0]} << 32) | k[1];
}

}  // namespace

std::array<std::uint32_t, 4> philox4x32(std::array<std::uint32_t, 4> c,
                                        std::array<std::uint32_t, 2> k) {
  for (int round = 0; round < 10; ++round) {
    const std::uint64_t p0 = std::uint64_t{kPhiloxM0} * c[0];
    const std::uint64_t p1 = std::uint64_t{kPhiloxM1} * c[2];
    const auto hi0 = static_cast<std::uint32_t>(p0 >> 32), lo0 = static_cast<std::uint32_t>(p0);
    const auto hi1 = static_cast<std::uint32_t>(p1 >> 32), lo1 = static_cast<std::uint32_t>(p1);
    c = {hi1 ^ c[1] ^ k[0], lo1, hi0 ^ c[3] ^ k[1], lo0};
    k[0] += kPhiloxW0;
    k[1] += kPhiloxW1;
  }
  return c;
}

CounterRng::CounterRng(std::array<std::uint32_t, 2> key, std::uint64_t item)
    : key_(key),
      counter_{static_cast<std::uint32_t>(item), static_cast<std::uint32_t>(item >> 32), 0u, 0u} {}

void CounterRng::refill() {
  block_ = philox4x32(counter_, key_);
  if (++counter_[2] == 0) ++counter_[3];
  used_ = 0;
}

CounterRng::result_type CounterRng::operator()() {
  if (used_ == 4) refill();
  return block_[used_++];
}

std::uint64_t CounterRng::nextU64() {
  const std::uint64_t hi = (*this)();
  return (hi << 32) | (*this)();
}

double CounterRng::uniform() {
  return static_cast<double>(nextU64() >> 11) * 0x1.0p-53;
}

double CounterRng::normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double theta = 2.0 * 3.14159265358979323846 * u2;
  spare_normal_ = r * std::sin(theta);
  has_spare_normal_ = true;
  return r * std::cos(theta);
}

std::uint64_t CounterRng::below(std::uint64_t n) {
  if (n <= 1) return 0;
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t x = nextU64();
  while (x >= limit) x = nextU64();
  return x % n;
}

RandomStream::RandomStream(std::uint64_t seed) : key_(splitKey(splitmix64(seed))) {}

RandomStream RandomStream::child(std::string_view name) const {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a of the name
  for (unsigned char ch : name) {
    h ^= ch;
    h *= 0x100000001b3ull;
  }
  return RandomStream(splitKey(splitmix64(joinKey(key_) ^ splitmix64(h))));
}

RandomStream RandomStream::child(std::uint64_t index) const {
  return RandomStream(
      splitKey(splitmix64(joinKey(key_) ^ splitmix64(index ^ 0x5bd1e9955bd1e995ull))));
}

NormalTable::NormalTable() {
  auto rng = RandomStream(0x6e6f726d616c7462ull).at(0);
  for (auto& v : values_) v = static_cast<float>(rng.normal());
}

const NormalTable& NormalTable::shared() {
  static const NormalTable table;
  return table;
}

NormalTable::Reader NormalTable::reader(CounterRng& rng) const {
  const std::size_t offset = rng.below(kSize);
  const std::size_t stride = 2 * rng.below(kSize / 2) + 1;
  return Reader(values_.data(), offset, stride);
}

}  // namespace brigade
