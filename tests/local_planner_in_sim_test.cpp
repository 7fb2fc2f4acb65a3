// The local planner on what the simulator's sensors see: a box the prior map lacks stands on the
// UGV's global path; the Hokuyo sees it and the local plan goes around it.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "brigade/msgs/msgs.hpp"
#include "brigade/planning/local_planner.hpp"
#include "brigade/sim/simulation.hpp"
#include "brigade/testing/testing.hpp"

namespace brigade {
namespace {

TEST(LocalPlannerInSim, UgvGoesAroundAnUnmappedBoxSeenByItsPlanarLidar) {
  testing::TempDir dir;
  const auto src = std::filesystem::path(BRIGADE_SOURCE_DIR) / "scenarios/mbzirc2020_c3";
  std::filesystem::copy(src / "arena.yaml", dir / "arena.yaml");
  std::filesystem::create_directories(dir / "robots");
  std::filesystem::copy(src / "robots/siar.yaml", dir / "robots/siar.yaml");
  std::ofstream(dir / "s.yaml") << "name: t\narena: arena.yaml\n"
                                   "clutter:\n  - {name: crate, min: [-12.5, -8.8, 0.0], max: [-11.5, -7.2, 1.0], in_prior_map: false}\n"
                                   "robots:\n  - {name: siar, profile: robots/siar.yaml, start: [-15.0, -8.0, 0.0], yaw: 0.0}\n";
  auto scenario = sim::loadScenario(dir / "s.yaml");
  const auto profile = scenario.spec.robots[0].loaded;
  comm::InProcessNetwork net(1);
  sim::Simulation simulation(std::move(scenario), net);
  comm::Bus bus(net, "siar");
  std::optional<msgs::LaserScan> scan;
  auto sub = bus.subscribe<msgs::LaserScan>("siar/scan", [&](const msgs::LaserScan& s) { scan = s; });
  simulation.start();
  net.runUntil(Time::fromSeconds(0.2));
  ASSERT_TRUE(scan.has_value());

  planning::LocalPlannerParams p;
  p.planar = true;
  p.inflation_m = profile.ugv.radius_m;
  planning::LocalPlanner local(p, nullptr);  // no prior map: the box is news
  Pose3 sensor = simulation.truth(0).pose;   // the test stands in for localization
  sensor.translation() += sensor.linear() * profile.lidar2d.offset;
  local.addScan(*scan, sensor);
  const Eigen::Vector3d robot = simulation.truth(0).pose.translation();
  const auto plan = local.plan(robot, {robot, robot + Eigen::Vector3d(7.0, 0.0, 0.0)});
  ASSERT_TRUE(plan.found) << plan.failure;
  EXPECT_TRUE(plan.global_path_blocked);
  // The plan never enters the crate, and keeps the robot's radius (less a cell diagonal) off the
  // faces the scan saw (its far side is hidden from one scan; the next scans would show it).
  for (const auto& q : plan.path) {
    if (q.x() > -13.5 && q.x() < -11.5) {
      EXPECT_GT(std::abs(q.y() + 8.0), 0.8 + profile.ugv.radius_m - 0.2 * std::sqrt(2.0)) << q.transpose();
    }
  }
  for (std::size_t i = 1; i < plan.path.size(); ++i)
    for (double t = 0; t <= 1.0; t += 0.01) {
      const Eigen::Vector3d q = plan.path[i - 1] + t * (plan.path[i] - plan.path[i - 1]);
      const bool inside = q.x() > -12.5 && q.x() < -11.5 && q.y() > -8.8 && q.y() < -7.2;
      EXPECT_FALSE(inside) << q.transpose();
    }
}

}  // namespace
}  // namespace brigade
