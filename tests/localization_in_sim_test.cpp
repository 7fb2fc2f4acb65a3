// The robot's localization node on the simulator's topics: an M210 flies its scripted loop with
// its LOAM node, and the MCL node localizes it on the arena's prior map (the simulator's mapped
// surfaces, `map truth`) with LIDAR, altimeter, compass and GPS, from its own onboard file.
#include <filesystem>

#include <gtest/gtest.h>

#include "brigade/robot/localization_node.hpp"
#include "brigade/robot/odometry_node.hpp"
#include "brigade/sim/prior_map_export.hpp"
#include "brigade/sim/scripted_pilot.hpp"
#include "brigade/sim/simulation.hpp"
#include "brigade/testing/testing.hpp"

namespace brigade {
namespace {

TEST(LocalizationInSim, MclFollowsAUavOnThePriorMap) {
  testing::TempDir dir;
  const auto src = std::filesystem::path(BRIGADE_SOURCE_DIR) / "scenarios/mbzirc2020_c3";
  auto scenario = sim::loadScenario(testing::writeArenaScenario(dir, {"{name: m210_1, profile: robots/m210.yaml, start: [-1.0, -12.0, 0.0], yaw: 1.5708}"}, "seed: 5\n"));
  const map::VoxelGrid prior = sim::priorMapGrid(scenario.world);
  const map::PriorMapCalibration calibration = sim::truthCalibration(scenario);
  const auto onboard = robot::loadOnboardConfig(src / "onboard/m210.yaml");
  const map::LikelihoodGrid grid = map::LikelihoodGrid::build(prior, onboard.localization.sigma_m);
  const GeoPoint datum{scenario.spec.geo_origin[0], scenario.spec.geo_origin[1], scenario.spec.geo_origin[2]};
  comm::InProcessNetwork net(1);
  sim::Simulation simulation(std::move(scenario), net);
  sim::ScriptedPilots pilots(simulation, net);
  comm::Bus bus(net, "m210_1");
  const Pose3 start = makePose(-1.0, -12.0, 0.0, 0, 0, 1.5708);
  robot::OdometryNode odometry(bus, "m210_1", onboard, start, RandomStream(7).child("odometry"));
  robot::LocalizationNode localization(bus, "m210_1", onboard, prior, grid, calibration, datum, start,
                                       RandomStream(7).child("mcl"), RandomStream(7).child("mcl_compute"));
  std::vector<msgs::Pose> poses;
  std::size_t corrections = 0;
  std::vector<std::pair<Time, Pose3>> truth;
  auto s1 = bus.subscribe<msgs::Pose>("m210_1/pose", [&](const msgs::Pose& m) { poses.push_back(m); });
  auto s2 = bus.subscribe<msgs::Pose>("m210_1/map_to_odom", [&](const msgs::Pose&) { ++corrections; });
  auto s3 = bus.subscribe<msgs::Odometry>("/sim/m210_1/ground_truth",
                                          [&](const msgs::Odometry& m) { truth.emplace_back(m.header.stamp, m.pose); });
  simulation.start();
  pilots.start();
  net.runUntil(Time::fromSeconds(30.0));

  // Updates past the paper's 0.2 m / 0.1 rad thresholds while it flies: dozens.
  ASSERT_GE(poses.size(), 30u);
  EXPECT_EQ(corrections, poses.size());
  double worst = 0;
  std::size_t j = 0;
  for (const auto& p : poses) {
    while (j + 1 < truth.size() && truth[j + 1].first <= p.header.stamp) ++j;
    if (p.header.stamp.seconds() < 8.0) continue;  // take-off: the filter settles on the first scans
    worst = std::max(worst, (p.pose.translation() - truth[j].second.translation()).norm());
    EXPECT_LT(std::abs(angleDifference(yawOf(p.pose), yawOf(truth[j].second))), 0.05) << p.header.stamp.seconds();
  }
  EXPECT_LT(worst, 0.5);
  RecordProperty("poses", static_cast<int>(poses.size()));
  RecordProperty("worst_error_m", std::to_string(worst));
  RecordProperty("ms_per_step", std::to_string(localization.statistics().total_ms / localization.statistics().steps));
  EXPECT_EQ(poses.back().health, msgs::LocalizationHealth::Converged);
  EXPECT_EQ(localization.statistics().relocalizations, 0u);
}

}  // namespace
}  // namespace brigade
