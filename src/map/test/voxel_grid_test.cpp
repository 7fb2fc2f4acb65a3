#include <gtest/gtest.h>

#include "brigade/core/error.hpp"
#include "brigade/io/octomap_io.hpp"
#include "brigade/map/distance_field.hpp"
#include "brigade/map/voxel_grid.hpp"
#include "brigade/testing/testing.hpp"

namespace brigade::map {
namespace {

TEST(GridGeometry, WorldAndIndexRoundTrip) {
  const auto g = GridGeometry::covering({-1.05, 0, 2}, {1.0, 0.5, 3}, 0.1);
  EXPECT_NEAR(g.origin.x(), -1.1, 1e-12);
  EXPECT_EQ(g.size, Eigen::Vector3i(21, 5, 10));
  const Eigen::Vector3i c(7, 3, 9);
  EXPECT_EQ(g.cellOf(g.centerOf(c)), c);
  EXPECT_EQ(g.cellAt(g.indexOf(c)), c);
  EXPECT_FALSE(g.contains(Eigen::Vector3d(1.01, 0.2, 2.5)));
  EXPECT_THROW(GridGeometry::covering({0, 0, 0}, {-1, 1, 1}, 0.1), Error);
  EXPECT_THROW(GridGeometry::covering({0, 0, 0}, {1, 1, 1}, 0.0), Error);
}

TEST(VoxelGrid, PrunedLeavesExpandToAllTheirCells) {
  io::OctomapLeaves leaves;
  leaves.resolution = 0.5;
  leaves.occupied.push_back({Eigen::Vector3d(1.0, 1.0, 1.0), 1.0});  // 2 x 2 x 2 cells
  leaves.free.push_back({Eigen::Vector3d(0.25, 0.25, 0.25), 0.5});
  const auto grid = voxelGridFromOctomap(leaves, 0.5);
  EXPECT_EQ(grid.count(CellState::Occupied), 8u);
  EXPECT_EQ(grid.count(CellState::Free), 1u);
  EXPECT_EQ(grid.atWorld({1.2, 0.7, 1.4}), CellState::Occupied);
  EXPECT_EQ(grid.atWorld({0.2, 0.2, 0.2}), CellState::Free);
  EXPECT_EQ(grid.atWorld({-0.2, 0.2, 0.2}), CellState::Unknown);  // padding
  EXPECT_THROW(voxelGridFromOctomap(io::OctomapLeaves{}), Error);
}

TEST(VoxelGrid, SliceTakesTheBandOfCentres) {
  GridGeometry g;
  g.resolution = 1.0;
  g.size = {3, 1, 4};
  VoxelGrid grid(g);
  grid.set({0, 0, 3}, CellState::Occupied);  // centre z 3.5: above the band
  grid.set({1, 0, 1}, CellState::Occupied);
  grid.set({2, 0, 0}, CellState::Free);
  const auto s = sliceBetween(grid, 0.0, 2.0);
  EXPECT_EQ(s.geometry().size.z(), 1);
  EXPECT_EQ(s.at({0, 0, 0}), CellState::Unknown);
  EXPECT_EQ(s.at({1, 0, 0}), CellState::Occupied);
  EXPECT_EQ(s.at({2, 0, 0}), CellState::Free);
}

TEST(VoxelGrid, ArenaMapExpandsToTheReadmeCellCount) {
  BRIGADE_REQUIRE_DATA("maps/mbzirc_challenge3.bt");
  const auto leaves = io::readOctomap(brigade::testing::sharedData("maps/mbzirc_challenge3.bt"));
  const auto grid = voxelGridFromOctomap(leaves);
  EXPECT_EQ(grid.count(CellState::Occupied), 148633u);
  // The planning issue's probes: (-15, 0, 5) is unknown, (-20, -10, 3) known free.
  EXPECT_EQ(grid.atWorld({-15, 0, 5}), CellState::Unknown);
  EXPECT_EQ(grid.atWorld({-20, -10, 3}), CellState::Free);
  const auto field = computeDistanceField(grid);
  EXPECT_EQ(field.geometry().cellCount(), grid.geometry().cellCount());
  EXPECT_GT(field.atWorld({-20, -10, 3}), 0.2f);
}

}  // namespace
}  // namespace brigade::map
