// The robot's localization node on the simulator's topics: an M210 flies its scripted loop with
// its LOAM node, and the MCL node localizes it on the arena's prior map (the simulator's mapped
// surfaces, `map truth`) with LIDAR, altimeter, compass and GPS, from its own onboard file.
#include <filesystem>

#include <gtest/gtest.h>

#include "brigade/robot/localization_node.hpp"
#include "brigade/robot/odometry_node.hpp"
#include "brigade/sim/mapping_pilot.hpp"
#include "brigade/sim/prior_map_export.hpp"
#include "brigade/sim/scripted_pilot.hpp"
#include "brigade/sim/simulated_odometry.hpp"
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

// Without LOAM: the simulator's odometry stand-in drifts as specified, and the MCL node on the raw
// sweep (deskewed with that odometry) follows the robot on the prior map.
struct SimulatedRun {
  std::vector<msgs::Pose> poses;
  std::vector<std::pair<Time, Pose3>> truth;
  std::vector<msgs::Odometry> odometry;
  double worst_after_s = 0;   ///< worst position error of the poses after `settle_s`
  double worst_yaw = 0;
  robot::LocalizationNodeStatistics stats;
};

SimulatedRun runWithSimulatedOdometry(const std::string& robot_line, const std::string& name, const char* onboard_file,
                                      double seconds, double settle_s, bool drive, int lidar_columns = 0) {
  testing::TempDir dir;
  const auto src = std::filesystem::path(BRIGADE_SOURCE_DIR) / "scenarios/mbzirc2020_c3";
  auto scenario = sim::loadScenario(testing::writeArenaScenario(dir, {robot_line}, "seed: 5\n"));
  for (auto& r : scenario.spec.robots) {
    r.loaded.thermal_cameras.clear();  // not needed here
    if (lidar_columns > 0) r.loaded.lidar.columns = lidar_columns;
  }
  const map::VoxelGrid prior = sim::priorMapGrid(scenario.world);
  const map::PriorMapCalibration calibration = sim::truthCalibration(scenario);
  auto onboard = robot::loadOnboardConfig(src / "onboard" / onboard_file);
  onboard.odometry_source = "simulated";
  const map::LikelihoodGrid grid = map::LikelihoodGrid::build(prior, onboard.localization.sigma_m);
  const GeoPoint datum{scenario.spec.geo_origin[0], scenario.spec.geo_origin[1], scenario.spec.geo_origin[2]};
  const auto& spec = scenario.spec.robots.front();
  const Pose3 start = makePose(spec.start.x(), spec.start.y(), spec.start.z(), 0, 0, spec.yaw);
  comm::InProcessNetwork net(1);
  sim::Simulation simulation(std::move(scenario), net);
  std::unique_ptr<sim::ScriptedPilots> scripted;
  std::unique_ptr<sim::MappingPilots> mapping;
  if (drive) mapping = std::make_unique<sim::MappingPilots>(simulation, net);
  else scripted = std::make_unique<sim::ScriptedPilots>(simulation, net);
  comm::Bus bus(net, name);
  sim::SimulatedOdometry odometry(simulation, net, name, {}, RandomStream(7).child("odometry"));
  robot::LocalizationNode localization(bus, name, onboard, prior, grid, calibration, datum, start,
                                       RandomStream(7).child("mcl"), RandomStream(7).child("mcl_compute"));
  SimulatedRun run;
  auto s1 = bus.subscribe<msgs::Pose>(name + "/pose", [&](const msgs::Pose& m) { run.poses.push_back(m); });
  auto s2 = bus.subscribe<msgs::Odometry>(name + "/odom", [&](const msgs::Odometry& m) { run.odometry.push_back(m); });
  auto s3 = bus.subscribe<msgs::Odometry>("/sim/" + name + "/ground_truth",
                                          [&](const msgs::Odometry& m) { run.truth.emplace_back(m.header.stamp, m.pose); });
  simulation.start();
  if (mapping) mapping->start();
  if (scripted) scripted->start();
  net.runUntil(Time::fromSeconds(seconds));
  std::size_t j = 0;
  for (const auto& p : run.poses) {
    while (j + 1 < run.truth.size() && run.truth[j + 1].first <= p.header.stamp) ++j;
    if (p.header.stamp.seconds() < settle_s) continue;
    run.worst_after_s = std::max(run.worst_after_s, (p.pose.translation() - run.truth[j].second.translation()).norm());
    run.worst_yaw = std::max(run.worst_yaw, std::abs(angleDifference(yawOf(p.pose), yawOf(run.truth[j].second))));
  }
  run.stats = localization.statistics();
  return run;
}

// One flight with the trial's --fast sweep (512 columns): the odometry as specified, and the MCL
// node on the raw sweep.
TEST(LocalizationInSim, SimulatedOdometryDriftsLikeLoamAndMclFollowsOnRawScans) {
  const std::string m210 = "{name: m210_1, profile: robots/m210.yaml, start: [-1.0, -12.0, 0.0], yaw: 1.5708}";
  const auto run = runWithSimulatedOdometry(m210, "m210_1", "m210.yaml", 30.0, 8.0, false, 512);
  // 10 Hz on the robot's host, frame odom.
  ASSERT_GE(run.odometry.size(), 295u);
  EXPECT_EQ(run.odometry.front().header.frame_id, "odom");
  EXPECT_TRUE(run.odometry.back().reliable);
  // The drift: the error after the flight against the distance flown, at LOAM's 0.2-0.5 %
  // (the loop's part of it: a scale error cancels on a closed loop, so the lower bound is loose).
  double flown = 0;
  for (std::size_t i = 1; i < run.truth.size(); ++i)
    flown += (run.truth[i].second.translation() - run.truth[i - 1].second.translation()).norm();
  std::size_t j = 0;
  const auto& last = run.odometry.back();
  while (j + 1 < run.truth.size() && run.truth[j + 1].first <= last.header.stamp) ++j;
  const double error = (last.pose.translation() - run.truth[j].second.translation()).norm();
  ASSERT_GT(flown, 20.0);
  EXPECT_GT(error, 0.0005 * flown);
  EXPECT_LT(error, 0.01 * flown) << "flown " << flown << " m";
  // The same seed, the same odometry.
  const auto again = runWithSimulatedOdometry(m210, "m210_1", "m210.yaml", 5.0, 8.0, false, 512);
  ASSERT_GE(again.odometry.size(), 40u);
  EXPECT_TRUE(again.odometry[40].pose.isApprox(run.odometry[40].pose, 1e-12));

  // The filter on the raw sweeps deskewed with that odometry.
  ASSERT_GE(run.poses.size(), 30u);
  EXPECT_LT(run.worst_after_s, 0.5);
  EXPECT_LT(run.worst_yaw, 0.05);
  EXPECT_EQ(run.poses.back().health, msgs::LocalizationHealth::Converged);
  EXPECT_EQ(run.stats.relocalizations, 0u);
  EXPECT_LE(run.stats.scans_dropped, 1u);  // at most the first, before any odometry
  RecordProperty("worst_error_m", std::to_string(run.worst_after_s));
}

TEST(LocalizationInSim, MclOnRawScansWithSimulatedOdometryUgv) {
  const auto run = runWithSimulatedOdometry("{name: siar, profile: robots/siar.yaml, start: [-7.2, -8.0, 0.0], yaw: 1.5708}",
                                            "siar", "siar.yaml", 30.0, 3.0, true);
  ASSERT_GE(run.poses.size(), 20u);
  EXPECT_LT(run.worst_after_s, 0.3);
  EXPECT_LT(run.worst_yaw, 0.05);
  EXPECT_EQ(run.poses.back().health, msgs::LocalizationHealth::Converged);
  EXPECT_EQ(run.stats.relocalizations, 0u);
  RecordProperty("worst_error_m", std::to_string(run.worst_after_s));
}

}  // namespace
}  // namespace brigade
