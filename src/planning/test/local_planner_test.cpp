#include <cmath>

#include <gtest/gtest.h>

#include "brigade/planning/local_planner.hpp"

namespace brigade::planning {
namespace {

/// Points on the faces of a box (as a LIDAR would return them), in the world frame.
msgs::PointCloud boxCloud(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, float step = 0.1f) {
  msgs::PointCloud c;
  for (float x = lo.x(); x <= hi.x(); x += step)
    for (float y = lo.y(); y <= hi.y(); y += step)
      for (float z = lo.z(); z <= hi.z(); z += step) {
        const bool face = x - lo.x() < step || hi.x() - x < step || y - lo.y() < step || hi.y() - y < step;
        if (face) c.points.emplace_back(x, y, z);
      }
  return c;
}

bool insideBox(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double margin) {
  return (p.array() > lo.array() - margin).all() && (p.array() < hi.array() + margin).all();
}

TEST(LocalPlanner, GoesAroundABoxTheGlobalPathRunsThrough) {
  LocalPlannerParams p;
  p.inflation_m = 0.4;
  LocalPlanner local(p, nullptr);
  local.addCloud(boxCloud({2.0f, -1.0f, 0.0f}, {3.0f, 1.0f, 4.0f}), Pose3::Identity());
  const std::vector<Eigen::Vector3d> global{{0, 0, 2}, {10, 0, 2}};
  const auto plan = local.plan({0, 0, 2}, global);
  ASSERT_TRUE(plan.found) << plan.failure;
  EXPECT_TRUE(plan.global_path_blocked);
  EXPECT_FALSE(plan.replan_global);
  // Every segment keeps out of the box grown by the robot radius less one cell diagonal (the grid
  // measures clearance between cell centres), sampled every 1 % of a segment.
  for (std::size_t i = 1; i < plan.path.size(); ++i)
    for (double t = 0; t <= 1.0; t += 0.01) {
      const Eigen::Vector3d q = plan.path[i - 1] + t * (plan.path[i] - plan.path[i - 1]);
      EXPECT_FALSE(insideBox(q, {2.0, -1.0, 0.0}, {3.0, 1.0, 4.0}, 0.4 - 0.2 * std::sqrt(2.0))) << q.transpose();
    }
  EXPECT_NEAR(plan.local_goal.x(), 5.0, 0.2);  // 5 m of look-ahead
}

TEST(LocalPlanner, KeepsTheClearGlobalPathForARobotPushedOffIt) {
  // A gust pushed the robot 0.8 m off a clear global path: the plan is the global path's own
  // stretch from the point closest to the robot, so the tracker sees the drift and takes it back
  // (a search from the robot's cell would start the new path where it drifted to).
  LocalPlannerParams p;
  p.inflation_m = 0.4;
  LocalPlanner local(p, nullptr);
  const std::vector<Eigen::Vector3d> global{{0, 0, 2}, {20, 0, 2}};
  const auto kept = local.plan({4, 0.8, 2}, global);
  ASSERT_TRUE(kept.found) << kept.failure;
  EXPECT_TRUE(kept.follows_global);
  ASSERT_GE(kept.path.size(), 2u);
  EXPECT_NEAR((kept.path.front() - Eigen::Vector3d(4, 0, 2)).norm(), 0.0, 1e-9);
  for (const auto& q : kept.path) EXPECT_NEAR(q.y(), 0.0, 1e-9) << q.transpose();
  EXPECT_NEAR(kept.local_goal.x(), 9.0, 0.2);
  // Farther off than keep_global_within_m with the way back clear: kept, the tracker takes it back.
  const auto back = local.plan({4, 2.5, 2}, global);
  ASSERT_TRUE(back.found) << back.failure;
  EXPECT_TRUE(back.follows_global);
  EXPECT_NEAR((back.path.front() - Eigen::Vector3d(4, 0, 2)).norm(), 0.0, 1e-9);
  // ... and with a wall between the robot and the path (off the path's own inflation): searched
  // from the robot. So it is without return_to_global.
  {
    LocalPlanner walled(p, nullptr);
    walled.addCloud(boxCloud({2.0f, 1.2f, 0.0f}, {6.0f, 1.6f, 4.0f}), Pose3::Identity());
    const auto searched = walled.plan({4, 2.5, 2}, global);
    ASSERT_TRUE(searched.found) << searched.failure;
    EXPECT_FALSE(searched.follows_global);
    EXPECT_NEAR((searched.path.front() - Eigen::Vector3d(4, 2.5, 2)).norm(), 0.0, 1e-9);
    LocalPlannerParams off = p;
    off.return_to_global = false;
    EXPECT_FALSE(LocalPlanner(off, nullptr).plan({4, 2.5, 2}, global).follows_global);
  }
  // An obstacle on the global path in the window: searched around it, not kept.
  local.addCloud(boxCloud({6.0f, -1.0f, 0.0f}, {7.0f, 1.0f, 4.0f}), Pose3::Identity());
  const auto around = local.plan({4, 0.8, 2}, global);
  ASSERT_TRUE(around.found) << around.failure;
  EXPECT_FALSE(around.follows_global);
  EXPECT_TRUE(around.global_path_blocked);
}

TEST(LocalPlanner, UgvUsesItsPlanarScan) {
  LocalPlannerParams p;
  p.planar = true;
  p.inflation_m = 0.5;
  LocalPlanner local(p, nullptr);
  // A Hokuyo at 0.35 m sees a wall segment 3 m ahead across the path.
  msgs::LaserScan scan;
  scan.angle_min = static_cast<float>(-0.75 * kPi);
  scan.angle_increment = static_cast<float>(1.5 * kPi / 1080);
  for (int i = 0; i <= 1080; ++i) {
    const double a = scan.angle_min + scan.angle_increment * i;
    const double r = std::abs(std::cos(a)) > 1e-6 ? 3.0 / std::cos(a) : 100.0;
    const double y = r * std::sin(a);
    scan.ranges.push_back(std::cos(a) > 0 && std::abs(y) <= 1.0 ? static_cast<float>(r) : std::numeric_limits<float>::quiet_NaN());
  }
  Pose3 sensor = Pose3::Identity();
  sensor.translation() = Eigen::Vector3d(0, 0, 0.35);
  local.addScan(scan, sensor);
  const auto plan = local.plan({0, 0, 0}, {{0, 0, 0}, {8, 0, 0}});
  ASSERT_TRUE(plan.found) << plan.failure;
  EXPECT_TRUE(plan.global_path_blocked);
  bool detoured = false;
  for (const auto& q : plan.path) detoured = detoured || std::abs(q.y()) > 1.2;
  EXPECT_TRUE(detoured);
  for (const auto& q : plan.path) EXPECT_EQ(q.z(), 0.0);
}

TEST(LocalPlanner, AWallAcrossTheWindowAsksForAGlobalReplan) {
  LocalPlannerParams p;
  LocalPlanner local(p, nullptr);
  local.addCloud(boxCloud({2.0f, -7.0f, -2.0f}, {2.3f, 7.0f, 6.0f}), Pose3::Identity());
  const auto plan = local.plan({0, 0, 2}, {{0, 0, 2}, {10, 0, 2}});
  EXPECT_FALSE(plan.found);
  EXPECT_TRUE(plan.replan_global);
  EXPECT_FALSE(plan.failure.empty());
}

TEST(LocalPlanner, PriorMapObstaclesCountButAreNotNews) {
  map::GridGeometry g;
  g.origin = {-10, -10, 0};
  g.resolution = 0.2;
  g.size = {100, 100, 30};
  map::VoxelGrid prior(g, map::CellState::Free);
  for (int z = 0; z < 20; ++z)
    for (int y = 45; y < 55; ++y)
      for (int x = 60; x < 65; ++x) prior.set({x, y, z}, map::CellState::Occupied);  // x 2..3 m, y -1..1 m
  LocalPlanner local(LocalPlannerParams{}, &prior);
  const auto plan = local.plan({0, 0, 2}, {{0, 0, 2}, {10, 0, 2}});
  ASSERT_TRUE(plan.found);
  EXPECT_FALSE(plan.global_path_blocked);  // the prior map knew it
  for (const auto& q : plan.path) EXPECT_FALSE(insideBox(q, {2.0, -1.0, 0.0}, {3.0, 1.0, 4.0}, 0.2));
}

}  // namespace
}  // namespace brigade::planning

#include "brigade/planning/global_planner.hpp"

namespace brigade::planning {
namespace {

map::NavGrid wallGrid() {
  // 10 x 6 m at 0.2 m, one layer, a wall x 4.0-4.4 m for y < 5 m.
  map::GridGeometry g;
  g.resolution = 0.2;
  g.size = {50, 30, 1};
  std::vector<std::uint8_t> blocked(g.cellCount(), 0);
  for (int y = 0; y < 25; ++y)
    for (int x = 20; x < 22; ++x) blocked[g.indexOf({x, y, 0})] = 1;
  return map::NavGrid(g, blocked, map::NavGridParams{.inflation_m = 0.2, .unknown_is_obstacle = false});
}

TEST(GlobalPlanner, SnapsAStartInsideAnObstacleAndRefusesOneTooDeep) {
  const auto grid = wallGrid();
  GlobalPlannerParams p;
  p.snap_radius_m = 0.5;
  GlobalPlanner planner(grid, p);
  // (4.05, 1) is inside the wall, 0.15 m from its west face (+ 0.2 m inflation): snapped.
  const auto snapped = planner.plan({4.05, 1.0, 0.1}, {8.0, 1.0, 0.1});
  ASSERT_TRUE(snapped.found) << snapped.failure;
  EXPECT_TRUE(snapped.start_snapped);
  EXPECT_LT((snapped.start - Eigen::Vector3d(4.05, 1.0, 0.1)).head<2>().norm(), 0.5 + 1e-9);
  EXPECT_TRUE(pathIsValid(snapped.grid_path, grid, false));
  EXPECT_NEAR(snapped.points.front().z(), 0.1, 1e-12);  // 2D paths keep the request's height
  // With no room to snap, the refusal says where and why.
  p.snap_radius_m = 0.1;
  p.return_from_outside_m = 1.0;
  GlobalPlanner strict(grid, p);
  const auto refused = strict.plan({4.2, 1.0, 0.0}, {8.0, 1.0, 0.0});
  EXPECT_FALSE(refused.found);
  EXPECT_NE(refused.failure.find("start (4.20, 1.00, 0.00) is inside an (inflated) obstacle and no free cell lies within 0.1 m"),
            std::string::npos)
      << refused.failure;
  const auto outside = strict.plan({-3.0, 1.0, 0.0}, {8.0, 1.0, 0.0});
  EXPECT_NE(outside.failure.find("is outside the map"), std::string::npos) << outside.failure;
  // Within return_from_outside_m (default 15 m) of the map: planned from the nearest point inside,
  // the way back in first (a UAV a manoeuvre carried past the arena's edge is not left there).
  const auto back = planner.plan({-3.0, 1.0, 0.0}, {8.0, 1.0, 0.0});
  ASSERT_TRUE(back.found) << back.failure;
  EXPECT_TRUE(back.start_snapped);
  EXPECT_NEAR((back.points.front() - Eigen::Vector3d(-3.0, 1.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_GT(back.points[1].x(), 0.0);
  EXPECT_GT(back.length_m, 11.0 - 1e-9);
  // Around the wall's end: longer than the straight line, clear of the wall.
  const auto around = planner.plan({1.0, 1.0, 0.0}, {8.0, 1.0, 0.0});
  ASSERT_TRUE(around.found);
  EXPECT_GT(around.length_m, 7.0 + 1.0);
  EXPECT_GE(around.min_clearance_m, 0.2);
}

}  // namespace
}  // namespace brigade::planning
