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

#include "brigade/core/angles.hpp"
#include "brigade/map/prior_map_calibration.hpp"

namespace brigade::map {
namespace {

// The paper's GPS faults against a mapped trajectory: minutes of drift at 0.033 m/s, then a 15 m
// jump; the fit must land on the true frame as if they were not there.
TEST(GpsFrameFit, IgnoresTheDriftAndTheJump) {
  const double yaw = 0.02;
  const Eigen::Vector2d t(1.5, -0.7);
  const Eigen::Rotation2Dd R(yaw);
  std::vector<Eigen::Vector2d> enu, mapped;
  std::uint32_t state = 12345;
  auto noise = [&] {  // a small LCG: +-0.5 m, deterministic
    state = state * 1664525u + 1013904223u;
    return (static_cast<double>(state >> 8) / 16777216.0 - 0.5);
  };
  for (int k = 0; k < 1200; ++k) {  // 240 s at 5 Hz round an 18 m loop
    const double s = k * 0.2;
    const Eigen::Vector2d map_xy = 18.0 * Eigen::Vector2d(std::cos(s / 7.2), std::sin(s / 7.2));
    Eigen::Vector2d fix = R.inverse() * (map_xy - t) + Eigen::Vector2d(noise(), noise());
    if (s > 60 && s < 150) fix += 0.033 * (s - 60) * Eigen::Vector2d(0.8, -0.6);  // drift, up to 3 m
    if (s > 180 && s < 200) fix += Eigen::Vector2d(15.0, 0.0);                      // the jump
    enu.push_back(fix);
    mapped.push_back(map_xy);
  }
  const GpsFrameFit fit = fitGpsFrame(enu, mapped);
  // The drift's first 0.5 m hide in the noise; what the gate lets through of it stays small.
  EXPECT_LT((fit.translation - t).norm(), 0.15);
  EXPECT_LT(std::abs(fit.yaw - yaw), 0.005);
  EXPECT_GT(fit.outliers, 100u);  // the jump's 100 fixes at least
  EXPECT_LT(fit.rms_m, 0.5);
  EXPECT_GT(fit.span_m, 30.0);
}

TEST(GpsFrameFit, IgnoresADriftOverHalfTheFlightInMetresOfNoise) {
  // The default scenario's M210 fault during a 240 s mapping flight: 0.05 / -0.03 m/s from 120 s
  // on (7 m by the end), in noise of about 1.5 m (the simulated GPS near the building).
  std::vector<Eigen::Vector2d> enu, mapped;
  std::uint32_t state = 99;
  auto uniform = [&] {
    state = state * 1664525u + 1013904223u;
    return static_cast<double>(state >> 8) / 16777216.0;
  };
  auto normal = [&] { return std::sqrt(-2.0 * std::log(uniform() + 1e-12)) * std::cos(2 * kPi * uniform()); };
  for (int k = 0; k < 1200; ++k) {
    const double s = k * 0.2;
    const Eigen::Vector2d map_xy = 18.0 * Eigen::Vector2d(std::cos(s / 7.2), std::sin(s / 7.2));
    Eigen::Vector2d fix = map_xy + 1.5 * Eigen::Vector2d(normal(), normal());
    if (s > 120) fix += (s - 120) * Eigen::Vector2d(0.05, -0.03);
    enu.push_back(fix);
    mapped.push_back(map_xy);
  }
  const GpsFrameFit fit = fitGpsFrame(enu, mapped);
  EXPECT_LT(fit.translation.norm(), 0.3);
  EXPECT_LT(std::abs(fit.yaw), 0.01);
  EXPECT_GT(fit.outliers, 300u);
}

TEST(GpsFrameFit, APlainLeastSquaresFitIsPulledByTheSameFaults) {
  // The reason for the gate: with every pair kept the jump alone moves the frame by metres.
  std::vector<Eigen::Vector2d> enu, mapped;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d p = 18.0 * Eigen::Vector2d(std::cos(k * 0.03), std::sin(k * 0.03));
    mapped.push_back(p);
    enu.push_back(k >= 150 ? Eigen::Vector2d(p + Eigen::Vector2d(15, 0)) : p);
  }
  const GpsFrameFit gated = fitGpsFrame(enu, mapped);
  EXPECT_LT(gated.translation.norm(), 1e-6);
  // Every pair within the gate: the least-squares answer.
  const GpsFrameFit ungated = fitGpsFrame(enu, mapped, 1e9);
  EXPECT_GT(ungated.translation.norm(), 3.0);
}

}  // namespace
}  // namespace brigade::map
