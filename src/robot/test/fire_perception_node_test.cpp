// The fire perception node over the Bus on synthetic sensors (a hot plate on a wall, the LIDAR
// seeing the wall), and the rule that no robot-side node listens to the simulator's truth.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "brigade/comm/in_process_network.hpp"
#include "brigade/map/likelihood_grid.hpp"
#include "brigade/robot/bus_extinguisher.hpp"
#include "brigade/robot/bus_platform.hpp"
#include "brigade/robot/fire_perception_node.hpp"
#include "brigade/robot/localization_node.hpp"
#include "brigade/robot/odometry_node.hpp"

namespace brigade::robot {
namespace {

const std::filesystem::path kOnboard = std::filesystem::path(BRIGADE_SOURCE_DIR) / "scenarios/mbzirc2020_c3/onboard";

void expectRobotTopicsOnly(const comm::InProcessNetwork& net, const std::string& host, const std::string& robot,
                           const std::vector<std::string>& must_have) {
  const auto topics = net.subscribedTopics(host);
  EXPECT_FALSE(topics.empty()) << host;
  for (const auto& t : topics) {
    EXPECT_NE(t.rfind("/sim/", 0), 0u) << host << " subscribes to the simulator's " << t;
    // Its own topics, or what the station relays to the team (the platform reads the mean wind).
    EXPECT_TRUE(t.rfind(robot + "/", 0) == 0 || t.rfind("team/", 0) == 0) << host << " subscribes to " << t << ", not one of " << robot << "'s topics";
  }
  for (const auto& t : must_have) EXPECT_NE(std::find(topics.begin(), topics.end(), t), topics.end()) << host << " misses " << t;
}

TEST(RobotSide, NoNodeSubscribesToTheSimulator) {
  // Every robot-side node on a host of its own, so the network lists exactly its subscriptions.
  comm::InProcessNetwork net(1);
  const auto m600 = loadOnboardConfig(kOnboard / "m600.yaml");
  const auto siar = loadOnboardConfig(kOnboard / "siar.yaml");
  const RandomStream stream = RandomStream(7).child("test");
  comm::Bus fire_uav(net, "fire_uav"), fire_ugv(net, "fire_ugv"), platform(net, "platform"), ext(net, "ext"), loam(net, "loam"), mcl(net, "mcl");
  FirePerceptionNode a(fire_uav, "m600_1", m600, nullptr, stream.child("a"));
  FirePerceptionNode b(fire_ugv, "siar_1", siar, nullptr, stream.child("b"));
  BusPlatform p(platform, "m600_1", true);
  BusExtinguisher e(ext, "siar_1");
  OdometryNode o(loam, "m600_1", m600, Pose3::Identity(), stream.child("o"));
  map::GridGeometry g;
  g.resolution = 0.2;
  g.size = {20, 20, 10};
  map::VoxelGrid grid(g, map::CellState::Free);
  for (int x = 0; x < 20; ++x)
    for (int y = 0; y < 20; ++y) grid.set({x, y, 0}, map::CellState::Occupied);  // a floor to localize on
  const auto likelihood = map::LikelihoodGrid::build(grid, m600.localization.sigma_m);
  LocalizationNode l(mcl, "m600_1", m600, grid, likelihood, map::PriorMapCalibration{}, GeoPoint{}, Pose3::Identity(), stream.child("f"),
                     stream.child("l"));
  expectRobotTopicsOnly(net, "fire_uav", "m600_1",
                        {"m600_1/thermal/front/image", "m600_1/thermal/nadir/image", "m600_1/lidar/points", "m600_1/pose", "m600_1/altitude"});
  expectRobotTopicsOnly(net, "fire_ugv", "siar_1", {"siar_1/thermal/front/image", "siar_1/pan_tilt/state", "siar_1/pose"});
  expectRobotTopicsOnly(net, "platform", "m600_1", {"m600_1/pose", "m600_1/flight_status"});
  expectRobotTopicsOnly(net, "ext", "siar_1", {"siar_1/pan_tilt/state", "siar_1/payload"});
  expectRobotTopicsOnly(net, "loam", "m600_1", {"m600_1/lidar/points", "m600_1/imu"});
  expectRobotTopicsOnly(net, "mcl", "m600_1", {"m600_1/odom", "m600_1/imu"});
}

// A UAV at `position` facing +x renders a 0.6 m plate at 110 deg C (on a wall x = wall_x, 64 deg C)
// through its front camera, and its LIDAR sees the wall.
struct Scene {
  double wall_x = 4.0;
  Eigen::Vector3d plate{4.0, 0.3, 2.6};  ///< inside the view (the camera looks 10 deg down)
  msgs::ThermalImage render(const ThermalCameraConfig& cam, const Pose3& body, Time stamp) const {
    msgs::ThermalImage img;
    img.header.stamp = stamp;
    const auto model = cam.model();
    img.width = model.width;
    img.height = model.height;
    img.intrinsics = model.intrinsics;
    img.celsius.assign(static_cast<std::size_t>(img.width) * img.height, 30.0f);
    const Pose3 T = body * cam.bodyFromOptical(PanTiltConfig{});
    for (int v = 0; v < img.height; ++v)
      for (int u = 0; u < img.width; ++u) {
        const Eigen::Vector3d d = T.linear() * model.ray(Eigen::Vector2d(u + 0.5, v + 0.5));
        if (d.x() <= 1e-6) continue;
        const Eigen::Vector3d p = T.translation() + d * ((wall_x - T.translation().x()) / d.x());
        const bool on_plate = std::abs(p.y() - plate.y()) < 0.3 && std::abs(p.z() - plate.z()) < 0.3;
        img.at(u, v) = on_plate ? 110.0f : 60.0f;
      }
    return img;
  }
  msgs::PointCloud sweep(const Pose3& body, const Pose3& lidar_mount, Time stamp) const {
    msgs::PointCloud c;
    c.header.stamp = stamp;
    const Pose3 lidar_from_map = (body * lidar_mount).inverse();
    for (double y = -3; y <= 3; y += 0.05)
      for (double z = 0; z <= 6; z += 0.1) c.points.push_back((lidar_from_map * Eigen::Vector3d(wall_x, y, z)).cast<float>());
    return c;
  }
};

TEST(FirePerceptionNode, TracksAPlateFromBusMessagesAndGivesItsBlobAndZone) {
  comm::InProcessNetwork net(3);
  comm::Bus sensors(net, "sensors"), robot(net, "m210_1");
  auto cfg = loadOnboardConfig(kOnboard / "m210.yaml");
  FirePerceptionNode node(robot, "m210_1", cfg, nullptr, RandomStream(3).child("latency"));
  const Scene scene;
  const auto& cam = *cfg.fire.byMount("front");
  // 4 s at 9 Hz, sliding 0.3 m/s to the left (the confirmation baseline), poses at 50 Hz.
  for (int k = 0; k <= 200; ++k) {
    const Time t = Time::fromSeconds(0.02 * k);
    const Pose3 body = makePose(1.0, -0.6 + 0.006 * k, 3.0, 0, 0, 0);
    net.runUntil(t);
    msgs::Pose pose;
    pose.header = {t, "map"};
    pose.pose = body;
    pose.covariance.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * 0.01;
    sensors.publish("m210_1/pose", pose);
    if (k % 5 == 0) sensors.publish("m210_1/lidar/points", scene.sweep(body, cfg.lidar.pose(), t));
    if (k % 11 == 0) sensors.publish("m210_1/thermal/front/image", scene.render(cam, body, t));
  }
  net.runUntil(Time::fromSeconds(4.1));
  EXPECT_EQ(node.statistics().errors, 0u) << node.statistics().last_error;
  EXPECT_GE(node.statistics().frames, 15u);
  EXPECT_GE(node.statistics().frames_with_lidar, 10u);
  const auto fires = node.tracks();
  ASSERT_EQ(fires.size(), 1u);
  EXPECT_LT((fires[0].position - scene.plate).norm(), 0.15) << fires[0].position.transpose();
  // The blob of the target, where its centre projects (a frame is at most 0.6 s old).
  const auto f = node.fire("front", scene.plate);
  ASSERT_TRUE(f);
  const Pose3 body = node.latestPose()->pose;
  const auto px = cam.model().project(cam.bodyFromOptical(PanTiltConfig{}).inverse() * (body.inverse() * scene.plate));
  ASSERT_TRUE(px);
  EXPECT_LT((f->pixel - *px).norm(), 8.0);  // the latest frame is up to one frame older than the pose
  EXPECT_FALSE(node.fire("nadir", scene.plate));  // the m210 has no nadir camera
  // The zone from the jet model at the 3 m attack distance.
  const auto zone = node.lockOnZone("front", scene.plate);
  ASSERT_TRUE(zone);
  const auto expected = lockOnZoneFor(cfg.fire, cam, body.inverse() * scene.plate);
  EXPECT_NEAR((zone->center - expected->zone.center).norm(), 0.0, 1e-9);
}

TEST(FirePerceptionNode, AnImageOfTheWrongSizeIsReportedNotUsed) {
  comm::InProcessNetwork net(3);
  comm::Bus sensors(net, "sensors"), robot(net, "m210_1");
  auto cfg = loadOnboardConfig(kOnboard / "m210.yaml");
  FirePerceptionNode node(robot, "m210_1", cfg, nullptr, RandomStream(3).child("latency"));
  msgs::Pose pose;
  pose.header.stamp = Time::fromSeconds(0.0);
  sensors.publish("m210_1/pose", pose);
  msgs::ThermalImage img;
  img.header.stamp = Time::fromSeconds(0.0);
  img.width = 160;
  img.height = 120;
  img.celsius.assign(160 * 120, 20.0f);
  sensors.publish("m210_1/thermal/front/image", img);
  net.runUntil(Time::fromSeconds(0.5));
  EXPECT_EQ(node.statistics().errors, 1u);
  EXPECT_NE(node.statistics().last_error.find("160"), std::string::npos) << node.statistics().last_error;
  OnboardConfig none = cfg;
  none.fire.cameras.clear();
  EXPECT_THROW(FirePerceptionNode(robot, "m210_1", none, nullptr, RandomStream(3).child("latency")), Error);
}

}  // namespace
}  // namespace brigade::robot
