#include "brigade/sim/prior_map_export.hpp"

#include <gtest/gtest.h>

#include "brigade/io/octomap_io.hpp"

namespace brigade::sim {
namespace {

World smallWorld() {
  World w;
  w.addMaterial({"concrete", 30, 0.95});
  w.bounds_min = {-2, -2, -0.2};
  w.bounds_max = {2, 2, 2};
  const auto ground = w.addSurface({"ground", 0, true});
  const auto wall = w.addSurface({"wall", 0, true});
  const auto clutter = w.addSurface({"clutter", 0, false});
  w.addSolidBox({-2, -2, -0.1}, {2, 2, 0}, ground);
  w.addSolidBox({1.0, -2, 0}, {1.4, 2, 2}, wall);
  w.addSolidBox({-1.0, -1.0, 0}, {-0.6, -0.6, 0.4}, clutter);
  return w;
}

TEST(PriorMapExport, MapsOnlyPriorSurfacesKeepingFacesCentred) {
  const auto grid = priorMapGrid(smallWorld(), 0.2);
  // The ground's top face (z = 0, on a cell boundary) fills the cells on both sides of it.
  EXPECT_EQ(grid.atWorld({0.1, 0.1, -0.1}), map::CellState::Occupied);
  EXPECT_EQ(grid.atWorld({0.1, 0.1, 0.1}), map::CellState::Occupied);
  EXPECT_EQ(grid.atWorld({0.1, 0.1, 0.3}), map::CellState::Free);
  // The wall's faces (x = 1.0 and 1.4) likewise; the air beyond is free.
  EXPECT_EQ(grid.atWorld({0.9, 0.1, 1.0}), map::CellState::Occupied);
  EXPECT_EQ(grid.atWorld({1.1, 0.1, 1.0}), map::CellState::Occupied);
  EXPECT_EQ(grid.atWorld({1.5, 0.1, 1.0}), map::CellState::Occupied);
  EXPECT_EQ(grid.atWorld({0.7, 0.1, 1.0}), map::CellState::Free);
  EXPECT_EQ(grid.atWorld({1.7, 0.1, 1.0}), map::CellState::Free);
  // Clutter is not in a prior map: its place is free.
  EXPECT_EQ(grid.atWorld({-0.9, -0.9, 0.3}), map::CellState::Free);
  EXPECT_EQ(grid.atWorld({-0.7, -0.7, 0.5}), map::CellState::Free);
}

TEST(PriorMapExport, WritesMapAndCalibration) {
  Scenario s;
  s.file = "/nonexistent/dir/none.yaml";  // no team file: GPS frame = map frame
  s.world = smallWorld();
  RobotSpec r;
  r.name = "m210_1";
  r.loaded.kind = "uav";
  r.loaded.imu.yaw_bias_rad = 0.04;
  r.loaded.imu.yaw_distortion_rad = 0.06;
  r.loaded.imu.yaw_noise_rad = 0.0;
  r.loaded.gps.noise_m = 0.7;
  s.spec.robots.push_back(r);
  const auto dir = std::filesystem::temp_directory_path() / ("brigade_truth_" + std::to_string(::getpid()));
  const auto report = exportPriorMapTruth(s, dir, 0.2);
  const auto leaves = io::readOctomap(dir / "map.bt");
  EXPECT_EQ(leaves.occupiedCellCount(), report.occupied_cells);
  EXPECT_GT(report.free_cells, 0u);
  const auto c = map::loadPriorMapCalibration(dir / "calibration.yaml");
  EXPECT_EQ(c.source, "truth");
  EXPECT_DOUBLE_EQ(c.compass_offset_rad, -0.04);
  EXPECT_DOUBLE_EQ(c.compass_sigma_rad, 0.03);
  EXPECT_DOUBLE_EQ(c.gps_sigma_m, 0.7);
  EXPECT_EQ(c.gps_to_map_xy, Eigen::Vector2d::Zero());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace brigade::sim
