#include <cmath>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "brigade/sim/lidar.hpp"
#include "brigade/sim/pan_tilt.hpp"

namespace brigade::sim {
namespace {

// A closed room 10 x 8 x 4 m around the origin: walls at x = +-5, y = +-4, floor -1, ceiling 3.
TriangleMesh room() {
  TriangleMesh m;
  m.addBox({-6, -5, -2}, {-5, 5, 4}, 0);
  m.addBox({5, -5, -2}, {6, 5, 4}, 0);
  m.addBox({-6, -5, -2}, {6, -4, 4}, 0);
  m.addBox({-6, 4, -2}, {6, 5, 4}, 0);
  m.addBox({-6, -5, -2}, {6, 5, -1}, 0);
  m.addBox({-6, -5, 3}, {6, 5, 4}, 0);
  return m;
}

double distanceToRoom(const Eigen::Vector3f& p) {
  return std::min({std::abs(p.x() - 5.0f), std::abs(p.x() + 5.0f), std::abs(p.y() - 4.0f), std::abs(p.y() + 4.0f),
                   std::abs(p.z() + 1.0f), std::abs(p.z() - 3.0f)});
}

TEST(Lidar, StaticScanLandsOnTheWallsWithinNoise) {
  const RayCaster caster(room());
  const LidarModel lidar(LidarParams{});
  const auto cloud = lidar.scan(caster, [](double) { return Pose3::Identity(); }, Time{}, RandomStream(1), "lidar");
  EXPECT_EQ(cloud.size(), lidar.raysPerScan());  // a closed room returns every ray
  EXPECT_TRUE(cloud.consistent() && cloud.hasRing() && cloud.hasTime());
  for (const auto& p : cloud.points) ASSERT_LT(distanceToRoom(p), 5 * 0.015 + 1e-3);
  // Ring r sits at elevation -16.6 + r * 33.2 / 15 degrees; times grow with the column.
  for (std::size_t i = 0; i < cloud.size(); i += 997) {
    const auto& p = cloud.points[i];
    const double elevation = std::atan2(p.z(), std::hypot(p.x(), p.y())) * 180 / kPi;
    EXPECT_NEAR(elevation, -16.6 + cloud.ring[i] * 33.2 / 15, 0.05);
    EXPECT_GE(cloud.time[i], 0.0f);
    EXPECT_LT(cloud.time[i], 0.1f);
  }
  EXPECT_LT(cloud.time.front(), cloud.time.back());
}

TEST(Lidar, MovingSensorSkewsTheScan) {
  const RayCaster caster(room());
  LidarParams p;
  p.range_noise_m = 0;
  const LidarModel lidar(p);
  // 10 m/s along +x: the first column (t = 0) sees the +x wall at 5 m, the last (t ~ 0.1 s) at ~4 m.
  const auto cloud = lidar.scan(caster, [](double t) { return makePose(10.0 * t, 0, 0); }, Time{}, RandomStream(1), "lidar");
  const int mid = 7;  // a ring close to horizontal
  const float first = cloud.points[mid].norm();
  const float last = cloud.points[cloud.size() - 16 + mid].norm();
  const double elev = (-16.6 + mid * 33.2 / 15) * kPi / 180;
  EXPECT_NEAR(first, 5.0 / std::cos(elev), 1e-3);
  EXPECT_NEAR(last, (5.0 - 10.0 * lidar.columnTime(2047)) / std::cos(elev), 0.01);
}

TEST(Lidar, ScansAreIdenticalWhateverTheThreadCount) {
  const RayCaster caster(room());
  const LidarModel lidar(LidarParams{});
  auto once = [&] {
    return lidar.scan(caster, [](double t) { return makePose(t, 0.5 * t, 0, 0, 0, t); }, Time{}, RandomStream(3).child("lidar"), "lidar");
  };
  msgs::PointCloud one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = once();
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = once();
  }
  EXPECT_EQ(one.points, two.points);
  EXPECT_EQ(one.ring, two.ring);
}

}  // namespace
}  // namespace brigade::sim

namespace brigade::sim {
namespace {

TEST(PlanarLidar, RangesRunCounterClockwiseOverItsField) {
  const RayCaster caster(room());
  PlanarLidarParams p;
  p.range_noise_m = 0;
  const PlanarLidarModel lidar(p);
  Pose3 pose = Pose3::Identity();
  pose.translation() = Eigen::Vector3d(0, 0, 1);
  const auto scan = lidar.scan(caster, pose, Time{}, RandomStream(1), "laser");
  ASSERT_EQ(scan.ranges.size(), 1081u);
  EXPECT_NEAR(scan.angle_min, -135.0 * kPi / 180.0, 1e-6);
  EXPECT_NEAR(scan.angle_increment, 0.25 * kPi / 180.0, 1e-7);
  EXPECT_NEAR(scan.ranges[540], 5.0, 1e-4);         // straight ahead: the wall at x = 5
  EXPECT_NEAR(scan.ranges[540 + 360], 4.0, 1e-4);   // 90 deg to the left: y = 4
  EXPECT_NEAR(scan.ranges[540 - 360], 4.0, 1e-4);   // to the right: y = -4
  EXPECT_NEAR(scan.scan_time, 0.025f, 1e-7);
}

TEST(PanTilt, SlewsAtItsRateWithinItsLimits) {
  PanTiltUnit unit(PanTiltParams{});
  msgs::PanTiltCommand c;
  c.pan = 1.0;
  c.tilt = 2.0;  // beyond the 60 deg limit
  unit.command(c);
  for (int k = 0; k < 50; ++k) unit.step(0.01);
  EXPECT_NEAR(unit.pan(), 0.5 * 60 * kPi / 180, 1e-9);
  for (int k = 0; k < 200; ++k) unit.step(0.01);
  EXPECT_NEAR(unit.pan(), 1.0, 1e-9);
  EXPECT_NEAR(unit.tilt(), 60 * kPi / 180, 1e-9);
  c.mode = msgs::PanTiltCommand::Mode::Velocity;
  c.pan = -0.2;
  c.tilt = 0;
  unit.command(c);
  for (int k = 0; k < 100; ++k) unit.step(0.01);
  EXPECT_NEAR(unit.pan(), 0.8, 1e-9);
}

}  // namespace
}  // namespace brigade::sim
