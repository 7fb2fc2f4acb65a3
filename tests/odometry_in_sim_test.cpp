// LOAM on the simulator's OS1-16: an M210 takes off and flies its scripted loop round the
// building while the robot's odometry node, configured from its own onboard file, estimates its
// pose from <robot>/lidar/points and <robot>/imu alone. The test compares with the truth at
// each estimate's own stamp (the estimate arrives one sweep plus the compute latency later).
#include <filesystem>

#include <gtest/gtest.h>

#include "brigade/robot/odometry_node.hpp"
#include "brigade/sim/scripted_pilot.hpp"
#include "brigade/sim/simulation.hpp"
#include "brigade/testing/testing.hpp"

namespace brigade {
namespace {

TEST(OdometryInSim, LoamFollowsAUavFromItsOwnTopics) {
  testing::TempDir dir;
  const auto src = std::filesystem::path(BRIGADE_SOURCE_DIR) / "scenarios/mbzirc2020_c3";
  auto scenario = sim::loadScenario(testing::writeArenaScenario(dir, {"{name: m210_1, profile: robots/m210.yaml, start: [-1.0, -12.0, 0.0], yaw: 1.5708}"}, "seed: 3\n"));
  const auto onboard = robot::loadOnboardConfig(src / "onboard/m210.yaml");
  comm::InProcessNetwork net(1);
  sim::Simulation simulation(std::move(scenario), net);
  sim::ScriptedPilots pilots(simulation, net);
  comm::Bus bus(net, "m210_1");
  const Pose3 start = makePose(-1.0, -12.0, 0.0, 0, 0, 1.5708);  // the surveyed start (team file)
  robot::OdometryNode node(bus, "m210_1", onboard, start, RandomStream(7).child("odometry"));
  std::vector<msgs::Odometry> odom;
  std::size_t registered = 0;
  std::vector<std::pair<Time, Pose3>> truth;
  double oldest_s = 0;  // the age of a pose when it arrives: the node's latency, not a sweep more
  auto s1 = bus.subscribe<msgs::Odometry>("m210_1/odom", [&](const msgs::Odometry& m, const comm::MessageInfo& i) {
    odom.push_back(m);
    oldest_s = std::max(oldest_s, toSeconds(i.received - m.header.stamp));
  });
  auto s2 = bus.subscribe<msgs::PointCloud>("m210_1/lidar/registered", [&](const msgs::PointCloud&) { ++registered; });
  auto s3 = bus.subscribe<msgs::Odometry>("/sim/m210_1/ground_truth",
                                          [&](const msgs::Odometry& m) { truth.emplace_back(m.header.stamp, m.pose); });
  simulation.start();
  pilots.start();
  net.runUntil(Time::fromSeconds(25.0));

  // 10 Hz in, 10 Hz out, each a sweep plus the modelled latency after its scan started.
  ASSERT_GE(odom.size(), 245u);
  EXPECT_EQ(registered, odom.size());
  EXPECT_EQ(node.statistics().unreliable, 0u);
  // Each pose is of its sweep's end, so it arrives the compute latency old (25 +- 5 ms, at least
  // 10 ms), never the 0.1 s sweep more that a sweep-start pose is.
  EXPECT_LT(oldest_s, 0.06);
  double worst = 0, worst_yaw = 0;
  std::size_t j = 0;
  for (const auto& o : odom) {
    if (o.header.stamp < truth.front().first) continue;  // before the first physics step
    while (j + 1 < truth.size() && truth[j + 1].first <= o.header.stamp) ++j;
    ASSERT_LE(truth[j].first, o.header.stamp);
    worst = std::max(worst, (o.pose.translation() - truth[j].second.translation()).norm());
    worst_yaw = std::max(worst_yaw, std::abs(angleDifference(yawOf(o.pose), yawOf(truth[j].second))));
  }
  // Take-off, a 6 m climb and 40 m of the loop: the mapping flight's 0.3 m bound over its whole
  // length leaves this part a fraction of it.
  EXPECT_LT(worst, 0.2);
  EXPECT_LT(worst_yaw, 0.01);
  EXPECT_GT((simulation.truth(0).pose.translation() - start.translation()).norm(), 20.0);  // it did fly
  RecordProperty("ms_per_scan_mean", std::to_string(node.statistics().total_ms / static_cast<double>(node.statistics().scans)));
  RecordProperty("worst_error_m", std::to_string(worst));
  const auto& st = node.statistics();
  RecordProperty("ms_extract_s2s_mapping", std::to_string(st.extract_ms / st.scans) + " " + std::to_string(st.scan_to_scan_ms / st.scans) +
                                               " " + std::to_string(st.mapping_ms / st.scans));
}

}  // namespace
}  // namespace brigade
