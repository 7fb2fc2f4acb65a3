#include <cmath>

#include <gtest/gtest.h>

#include "brigade/odometry/features.hpp"
#include "brigade/odometry/lidar_odometry.hpp"
#include "brigade/odometry/organized_scan.hpp"
#include "synthetic_scan.hpp"

namespace brigade::odometry {
namespace {

using testing::Box;
using testing::ScanSpec;
using testing::World;

/// Distance covered at time t when accelerating from rest to `speed` over the first second (a
/// robot starts at rest: its first scan, which nothing deskews, is not skewed).
double fromRest(double t, double speed) { return t < 1 ? 0.5 * speed * t * t : 0.5 * speed + speed * (t - 1); }

TEST(FeatureExtraction, EdgesOnTheCornerAndPlanesOnTheWalls) {
  // Inside a room, looking at a convex pillar corner at (4, 0): edges must sit on the pillar's
  // vertical edges or the room's corners, planes on a wall, floor or ceiling.
  World w;
  w.boxes.push_back({{-10, -10, -1.5}, {10, 10, 4}, true});
  w.boxes.push_back({{4, -1, -1.5}, {6, 1, 4}});
  const Pose3 pose = Pose3::Identity();
  ScanSpec spec;
  spec.columns = 2048;
  const auto cloud = testing::scanWorld(w, [&](double) { return pose; }, spec);
  const FeatureParams params;
  const auto scan = organizeScan(cloud, params);
  const auto f = extractFeatures(scan, params);
  ASSERT_GT(f.sharp.size(), 10u);
  ASSERT_GT(f.flat.size(), 100u);
  auto near_vertical_edge = [&](const Eigen::Vector3f& p) {
    const double xs[] = {4, 6, -10, 10}, ys[] = {-1, 1, -10, 10};
    for (double x : xs)
      for (double y : ys)
        if (std::hypot(p.x() - x, p.y() - y) < 0.15) return true;
    // Horizontal edges: wall meets floor/ceiling, pillar meets nothing (it spans floor to ceiling).
    return std::abs(p.z() + 1.5) < 0.15 || std::abs(p.z() - 4) < 0.15;
  };
  int on_edge = 0;
  for (const auto& p : f.sharp.points) on_edge += near_vertical_edge(p);
  EXPECT_GE(on_edge, static_cast<int>(0.9 * f.sharp.size())) << on_edge << " of " << f.sharp.size();
  auto on_plane = [&](const Eigen::Vector3f& p) {
    const double d[] = {std::abs(p.x() - 10), std::abs(p.x() + 10), std::abs(p.y() - 10), std::abs(p.y() + 10),
                        std::abs(p.z() + 1.5), std::abs(p.z() - 4), std::abs(p.x() - 4), std::abs(p.y() - 1),
                        std::abs(p.y() + 1)};
    for (double v : d)
      if (v < 0.01) return true;
    return false;
  };
  for (const auto& p : f.flat.points) EXPECT_TRUE(on_plane(p)) << p.transpose();
  // Flat points are never next to an edge (their +-5 neighbours are on one plane).
  int flat_near_edge = 0;
  for (const auto& p : f.flat.points) flat_near_edge += near_vertical_edge(p) && std::abs(p.z()) < 1.0;
  EXPECT_LE(flat_near_edge, static_cast<int>(0.05 * f.flat.size()));
}

TEST(Deskew, AFastRotationIsStraightened) {
  // Yawing at 3 rad/s, the sweep's last column fires 0.3 rad later than its first.
  World w;
  w.boxes.push_back({{-8, -6, -1.5}, {9, 7, 4}, true});
  const double rate = 3.0;
  auto pose_at = [&](double t) { return makePose(0, 0, 0, 0, 0, rate * t); };
  ScanSpec spec;
  const auto cloud = testing::scanWorld(w, pose_at, spec);
  const FeatureParams params;
  auto worst_wall_error = [&](const OrganizedScan& s) {
    double worst = 0;
    for (const auto& p : s.points) {
      const Eigen::Vector3d x = p.cast<double>();  // start frame == world frame
      const double d = std::min({std::abs(x.x() + 8), std::abs(x.x() - 9), std::abs(x.y() + 6), std::abs(x.y() - 7),
                                 std::abs(x.z() + 1.5), std::abs(x.z() - 4)});
      worst = std::max(worst, d);
    }
    return worst;
  };
  auto raw = organizeScan(cloud, params);
  EXPECT_GT(worst_wall_error(raw), 1.0);
  auto fixed = raw;
  deskewToStart(fixed, makePose(0, 0, 0, 0, 0, rate * spec.sweep_s), spec.sweep_s);
  // The knot table rounds a point's time to 1/256 of the sweep: 1.2 mrad at 10 m is 1.2 cm.
  EXPECT_LT(worst_wall_error(fixed), 0.03);
}

struct OdometryRun {
  std::vector<Pose3> truth, estimate;
  std::vector<bool> reliable;
};

OdometryRun runOdometry(const World& w, const std::function<Pose3(double)>& truth_at, int scans, OdometryParams params = {},
                double noise = 0.01) {
  OdometryRun run;
  const Pose3 base_from_lidar = makePose(0, 0, 0.3);
  LidarOdometry odom(params, base_from_lidar, truth_at(0.0));
  for (int k = 0; k < scans; ++k) {
    const double t0 = 0.1 * k;
    ScanSpec spec;
    spec.noise_m = noise;
    spec.seed = static_cast<unsigned>(k + 1);
    const auto cloud = testing::scanWorld(w, [&](double t) { return truth_at(t0 + t) * base_from_lidar; }, spec);
    const auto est = odom.process(cloud, t0);
    run.truth.push_back(truth_at(t0));
    run.estimate.push_back(est.pose);
    run.reliable.push_back(est.reliable);
  }
  return run;
}

TEST(LidarOdometry, StraightFlightIsRecovered) {
  // Up to 1.5 m/s forward, 0.2 m/s sideways and 0.3 m/s up, 6 s, past pillars and boxes.
  const World w = testing::structuredHall();
  auto truth = [](double t) {
    return makePose(-8 + fromRest(t, 1.5), -1 + fromRest(t, 0.2), 1.0 + fromRest(t, 0.3), 0, 0, 0.1);
  };
  const OdometryRun run = runOdometry(w, truth, 60);
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    EXPECT_TRUE(run.reliable[k]) << k;
    // A-LOAM class: well under 1 % of the 9.3 m flown.
    EXPECT_LT((run.truth[k].translation() - run.estimate[k].translation()).norm(), 0.05) << "scan " << k;
    EXPECT_LT(std::abs(angleDifference(yawOf(run.truth[k]), yawOf(run.estimate[k]))), 0.005) << "scan " << k;
  }
}

TEST(LidarOdometry, RotationInPlaceIsRecovered) {
  const World w = testing::structuredHall();
  auto truth = [](double t) { return makePose(0, 0, 1.2, 0, 0, fromRest(t, 0.8)); };
  const OdometryRun run = runOdometry(w, truth, 50);  // 3.6 rad in 5 s
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    // Without a gyro the constant-velocity deskew lags the spin-up to 0.8 rad/s by a few mrad.
    EXPECT_LT((run.truth[k].translation() - run.estimate[k].translation()).norm(), 0.04) << "scan " << k;
    EXPECT_LT(std::abs(angleDifference(yawOf(run.truth[k]), yawOf(run.estimate[k]))), 0.01) << "scan " << k;
  }
}

TEST(LidarOdometry, EmptyScanIsFlaggedAndFinite) {
  LidarOdometry odom({}, Pose3::Identity(), makePose(1, 2, 3));
  msgs::PointCloud empty;
  for (int k = 0; k < 3; ++k) {
    const auto est = odom.process(empty, 0.1 * k);
    EXPECT_TRUE(est.pose.matrix().allFinite());
    EXPECT_FALSE(est.reliable);
  }
}

TEST(LidarOdometry, NanPointsAreDroppedAndTheEstimateStaysFinite) {
  const World w = testing::structuredHall();
  LidarOdometry odom({}, Pose3::Identity(), makePose(0, 0, 1));
  auto truth = [](double t) { return makePose(fromRest(t, 0.5), 0, 1); };
  for (int k = 0; k < 8; ++k) {
    auto cloud = testing::scanWorld(w, [&](double t) { return truth(0.1 * k + t); });
    for (std::size_t i = 0; i < cloud.size(); i += 7) cloud.points[i] = Eigen::Vector3f::Constant(std::nanf(""));
    cloud.time[3] = std::nanf("");
    const auto est = odom.process(cloud, 0.1 * k);
    ASSERT_TRUE(est.pose.matrix().allFinite());
    EXPECT_NEAR(est.pose.translation().x(), truth(0.1 * k).translation().x(), 0.02);
  }
}

TEST(LidarOdometry, AllPointsAtOneRangeAreFlaggedNotGarbage) {
  // Inside a sphere every normal points at the sensor: no rotation is observable.
  LidarOdometry odom({}, Pose3::Identity(), Pose3::Identity());
  for (int k = 0; k < 4; ++k) {
    msgs::PointCloud cloud;
    for (int c = 0; c < 1024; ++c)
      for (int r = 0; r < 16; ++r) {
        const double az = -2 * kPi * c / 1024, el = (-16.6 + 33.2 * r / 15) * kPi / 180;
        cloud.points.push_back(Eigen::Vector3f(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)) * 8.f);
        cloud.ring.push_back(static_cast<std::uint16_t>(r));
        cloud.time.push_back(static_cast<float>(0.1 * c / 1024));
      }
    const auto est = odom.process(cloud, 0.1 * k);
    ASSERT_TRUE(est.pose.matrix().allFinite());
    EXPECT_LT(est.pose.translation().norm(), 0.05);
    if (k > 0) {
      EXPECT_FALSE(est.reliable) << "scan " << k;
    }
  }
}

TEST(LidarOdometry, CorridorAxisIsFlaggedAndFollowsThePrediction) {
  // An endless corridor along x: walls, floor and ceiling constrain everything but x.
  World w;
  w.boxes.push_back({{-1000, -1.5, -1.0}, {1000, 1.5, 2.0}, true});
  auto truth = [](double t) { return makePose(fromRest(t, 0.5), 0, 0, 0, 0, 0); };
  const OdometryRun run = runOdometry(w, truth, 20, {}, 0.005);
  int flagged = 0;
  for (std::size_t k = 1; k < run.truth.size(); ++k) {
    flagged += !run.reliable[k];
    ASSERT_TRUE(run.estimate[k].matrix().allFinite());
    // Lateral position and attitude stay measured.
    EXPECT_LT(std::abs(run.estimate[k].translation().y()), 0.05);
    EXPECT_LT(std::abs(run.estimate[k].translation().z()), 0.05);
    EXPECT_LT(std::abs(yawOf(run.estimate[k])), 0.01);
    // Along the axis nothing is measured: the estimate never runs away (it holds or predicts).
    EXPECT_LT(std::abs(run.estimate[k].translation().x()), 1.0 + 0.5 * 0.1 * k);
  }
  EXPECT_EQ(flagged, static_cast<int>(run.truth.size()) - 1);
}

}  // namespace
}  // namespace brigade::odometry
