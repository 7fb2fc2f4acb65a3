#include <cmath>

#include <gtest/gtest.h>

#include "brigade/core/random.hpp"
#include "brigade/map/distance_field.hpp"

namespace brigade::map {
namespace {

GridGeometry unitGrid(int x, int y, int z, double res = 1.0) {
  GridGeometry g;
  g.resolution = res;
  g.size = {x, y, z};
  return g;
}

TEST(DistanceField, MatchesBruteForceExactly) {
  const RandomStream stream = RandomStream(5).child("edt");
  for (int trial = 0; trial < 20; ++trial) {
    auto rng = stream.at(trial);
    const int nx = 3 + static_cast<int>(rng.below(14)), ny = 1 + static_cast<int>(rng.below(12)),
              nz = 1 + static_cast<int>(rng.below(9));
    VoxelGrid grid(unitGrid(nx, ny, nz, 0.25));
    std::vector<Eigen::Vector3i> sites;
    const double density = rng.uniform(0.01, 0.2);
    for (std::size_t i = 0; i < grid.geometry().cellCount(); ++i) {
      if (rng.bernoulli(density)) {
        grid.set(grid.geometry().cellAt(i), CellState::Occupied);
        sites.push_back(grid.geometry().cellAt(i));
      }
    }
    const auto field = computeDistanceField(grid);
    for (std::size_t i = 0; i < grid.geometry().cellCount(); ++i) {
      const Eigen::Vector3i c = grid.geometry().cellAt(i);
      double best = std::numeric_limits<double>::infinity();
      for (const auto& s : sites) best = std::min(best, (s - c).cast<double>().squaredNorm());
      const double expected = std::sqrt(best) * 0.25;
      if (sites.empty()) {
        ASSERT_TRUE(std::isinf(field.at(c)));
      } else {
        ASSERT_NEAR(field.at(c), expected, 1e-5) << "trial " << trial << " cell " << c.transpose();
      }
    }
  }
}

TEST(DistanceField, OutsideTheGridIsInfinitelyFar) {
  VoxelGrid grid(unitGrid(4, 4, 4));
  grid.set({1, 1, 1}, CellState::Occupied);
  const auto field = computeDistanceField(grid);
  EXPECT_EQ(field.atWorld({1.5, 1.5, 1.5}), 0.0f);
  EXPECT_FLOAT_EQ(field.atWorld({3.5, 1.5, 1.5}), 2.0f);
  EXPECT_TRUE(std::isinf(field.atWorld({-0.5, 0, 0})));
}

}  // namespace
}  // namespace brigade::map
