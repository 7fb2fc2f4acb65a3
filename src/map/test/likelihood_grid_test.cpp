#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "brigade/core/error.hpp"
#include "brigade/core/random.hpp"
#include "brigade/io/files.hpp"
#include "brigade/map/likelihood_grid.hpp"

namespace brigade::map {
namespace {

VoxelGrid randomGrid(std::uint64_t seed, std::vector<Eigen::Vector3i>* sites) {
  auto rng = RandomStream(seed).child("likelihood").at(0);
  GridGeometry g;
  g.resolution = 0.1;
  g.origin = {-0.7, 0.3, -0.2};
  g.size = {19, 11, 9};  // not multiples of the brick size, to exercise the padding
  VoxelGrid grid(g);
  for (std::size_t i = 0; i < g.cellCount(); ++i) {
    if (rng.bernoulli(0.02)) {
      grid.set(g.cellAt(i), CellState::Occupied);
      sites->push_back(g.cellAt(i));
    }
  }
  return grid;
}

// The requirement: the Gaussian of the true distance to the nearest occupied cell centre, within
// the 16-bit quantisation (half a step, 1 / 131070).
TEST(LikelihoodGrid, MatchesBruteForceNearestNeighbour) {
  std::vector<Eigen::Vector3i> sites;
  const VoxelGrid grid = randomGrid(3, &sites);
  ASSERT_FALSE(sites.empty());
  const double sigma = 0.12;
  const auto lg = LikelihoodGrid::build(grid, sigma);
  const auto& g = grid.geometry();
  for (std::size_t i = 0; i < g.cellCount(); ++i) {
    const Eigen::Vector3i c = g.cellAt(i);
    double best = std::numeric_limits<double>::infinity();
    for (const auto& s : sites) best = std::min(best, (g.centerOf(s) - g.centerOf(c)).norm());
    const double expected = std::exp(-best * best / (2 * sigma * sigma));
    ASSERT_NEAR(lg.quantizedAt(c) / LikelihoodGrid::kScale, expected, 0.5 / 65535 + 1e-9) << c.transpose();
    // The world lookup anywhere inside the cell reads the same cell.
    const Eigen::Vector3d inside = g.centerOf(c) + Eigen::Vector3d(0.04, -0.04, 0.03);
    ASSERT_EQ(lg.at(inside), lg.quantizedAt(c) / LikelihoodGrid::kScale);
  }
  EXPECT_EQ(lg.at(g.origin - Eigen::Vector3d(0.01, 0, 0)), 0.0);
  EXPECT_EQ(lg.at(g.maxCorner() + Eigen::Vector3d(0, 0.01, 0)), 0.0);
  EXPECT_EQ(lg.lookup(std::nanf(""), 0.f, 0.f), 0);
}

// The vector kernel (AVX2 where the CPU has it) must give exactly what lookup() gives, inside,
// outside and on the edges of the grid.
TEST(LikelihoodGrid, KernelMatchesLookupExactly) {
  std::vector<Eigen::Vector3i> sites;
  const VoxelGrid grid = randomGrid(5, &sites);
  const auto lg = LikelihoodGrid::build(grid, 0.1);
  auto rng = RandomStream(6).child("kernel").at(0);
  std::vector<float> px(300), py(300), pz(300);
  for (std::size_t j = 0; j < px.size(); ++j) {
    px[j] = static_cast<float>(rng.uniform(-1.5, 1.5));
    py[j] = static_cast<float>(rng.uniform(-1.0, 1.0));
    pz[j] = static_cast<float>(rng.uniform(-0.6, 0.6));
  }
  px[0] = std::nanf("");
  const std::size_t n = 24;
  std::vector<float> c(n), s(n), tx(n), ty(n), tz(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double yaw = rng.uniform(-3.2, 3.2);
    c[k] = static_cast<float>(std::cos(yaw)), s[k] = static_cast<float>(std::sin(yaw));
    tx[k] = static_cast<float>(rng.uniform(-0.5, 1.5));
    ty[k] = static_cast<float>(rng.uniform(0.0, 1.5));
    tz[k] = static_cast<float>(rng.uniform(-0.2, 0.8));
  }
  std::vector<std::uint32_t> sums(n, 7), expected(n, 7);
  lg.accumulate(px.data(), py.data(), pz.data(), px.size(), c.data(), s.data(), tx.data(), ty.data(), tz.data(), n,
                sums.data());
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < px.size(); ++j)
      expected[k] += lg.lookup(c[k] * px[j] - s[k] * py[j] + tx[k], s[k] * px[j] + c[k] * py[j] + ty[k], pz[j] + tz[k]);
  EXPECT_EQ(sums, expected);
  std::uint64_t total = 0;
  for (auto v : expected) total += v;
  EXPECT_GT(total, 7u * n) << "some points must land inside";
}

TEST(LikelihoodGrid, RefusesEmptyMapsAndSigmaBelowHalfACell) {
  GridGeometry g;
  g.resolution = 0.2;
  g.size = {4, 4, 4};
  VoxelGrid empty(g, CellState::Free);
  EXPECT_THROW(LikelihoodGrid::build(empty, 0.1), Error);
  VoxelGrid one(g);
  one.set({1, 1, 1}, CellState::Occupied);
  EXPECT_THROW(LikelihoodGrid::build(one, 0.09), Error);
  EXPECT_THROW(LikelihoodGrid::build(one, std::nan("")), Error);
  EXPECT_NO_THROW(LikelihoodGrid::build(one, 0.1));
}

TEST(LikelihoodGrid, CacheIsUsedOnlyForTheSameMapSigmaAndFormat) {
  const auto dir = std::filesystem::temp_directory_path() / ("brigade_lg_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::vector<Eigen::Vector3i> sites;
  VoxelGrid grid = randomGrid(4, &sites);
  bool cached = true;
  const auto first = LikelihoodGrid::loadOrBuild(grid, 0.1, dir, &cached);
  EXPECT_FALSE(cached);
  const auto second = LikelihoodGrid::loadOrBuild(grid, 0.1, dir, &cached);
  EXPECT_TRUE(cached);
  EXPECT_EQ(first.storage(), second.storage());
  EXPECT_EQ(second.sigma(), 0.1);

  // Another sigma: another file, rebuilt.
  LikelihoodGrid::loadOrBuild(grid, 0.11, dir, &cached);
  EXPECT_FALSE(cached);

  // The map changes: its hash changes, the old cache is not read.
  const auto old_hash = occupancyHash(grid);
  grid.set(sites.front(), CellState::Free);
  EXPECT_NE(occupancyHash(grid), old_hash);
  const auto changed = LikelihoodGrid::loadOrBuild(grid, 0.1, dir, &cached);
  EXPECT_FALSE(cached);
  EXPECT_NE(changed.storage(), first.storage());

  // A foreign or corrupted file under the right name is rebuilt, never used.
  const auto file = LikelihoodGrid::cacheFile(dir, occupancyHash(grid), 0.1);
  std::string bytes = io::readFileBytes(file);
  bytes[bytes.size() / 2] ^= 0x5a;
  io::writeFileAtomically(file, bytes);
  EXPECT_FALSE(LikelihoodGrid::readCache(file, occupancyHash(grid), 0.1).has_value());
  const auto repaired = LikelihoodGrid::loadOrBuild(grid, 0.1, dir, &cached);
  EXPECT_FALSE(cached);
  EXPECT_EQ(repaired.storage(), changed.storage());
  io::writeFileAtomically(file, bytes.substr(0, 100));
  EXPECT_FALSE(LikelihoodGrid::readCache(file, occupancyHash(grid), 0.1).has_value());
  // Asked with the wrong hash, a valid file is refused too.
  LikelihoodGrid::loadOrBuild(grid, 0.1, dir, &cached);
  EXPECT_FALSE(LikelihoodGrid::readCache(file, old_hash, 0.1).has_value());
  EXPECT_TRUE(LikelihoodGrid::readCache(file, occupancyHash(grid), 0.1).has_value());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace brigade::map
