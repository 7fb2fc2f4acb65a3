#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "brigade/io/pointcloud_io.hpp"
#include "brigade/odometry/registration.hpp"
#include "synthetic_scan.hpp"

namespace brigade::odometry {
namespace {

const std::filesystem::path kData = BRIGADE_SHARED_DATA;

Pose3 readMatrix(const std::filesystem::path& file) {
  std::ifstream in(file);
  Eigen::Matrix4d m;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) in >> m(i, j);
  Pose3 p;
  p.matrix() = m;
  return p;
}

double angleBetween(const Pose3& a, const Pose3& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

TEST(Registration, RecoversAKnownMotionOfASyntheticScan) {
  const auto world = testing::structuredHall();
  const Pose3 a = makePose(0, 0, 1.5), b = makePose(0.6, -0.3, 1.6, 0.01, -0.02, 0.15);
  auto ca = testing::scanWorld(world, [&](double) { return a; });
  auto cb = testing::scanWorld(world, [&](double) { return b; });
  const Pose3 truth = a.inverse() * b;  // maps b's points into a's frame
  const auto r = registerClouds(cb.points, ca.points, Pose3::Identity());
  EXPECT_LT((r.target_from_source.translation() - truth.translation()).norm(), 0.02);
  // Two 16-ring scans from different places sample different lines of the walls.
  EXPECT_LT(angleBetween(r.target_from_source, truth), 0.005);
  EXPECT_GT(r.fitness, 0.6);
  EXPECT_TRUE(r.converged);
}

TEST(Registration, CloudsThatDoNotOverlapDoNotConverge) {
  const auto world = testing::structuredHall();
  const auto a = testing::scanWorld(world, [](double) { return makePose(0, 0, 1.5); });
  std::vector<Eigen::Vector3f> far = a.points;
  for (auto& p : far) p += Eigen::Vector3f(500, 0, 0);  // nowhere near, beyond every match distance
  const auto r = registerClouds(far, a.points, Pose3::Identity());
  EXPECT_FALSE(r.converged);
}

TEST(Registration, PointsAtTheOriginAreDropped) {
  std::vector<Eigen::Vector3f> none(100, Eigen::Vector3f::Zero());
  const auto r = registerClouds(none, none, Pose3::Identity());
  EXPECT_EQ(r.source_points, 0u);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.target_from_source.isApprox(Pose3::Identity()));
}

struct RealPair {
  std::filesystem::path source, target, reference;
};

class RealScanPair : public ::testing::TestWithParam<int> {};

TEST_P(RealScanPair, LandsOnBothReferencesFromIdentityAndFromAnOffsetStart) {
  const RealPair pairs[] = {
      {kData / "lidar/small_gicp/source.ply", kData / "lidar/small_gicp/target.ply", kData / "lidar/small_gicp/T_target_source.txt"},
      {kData / "lidar/fast_gicp/251371071.pcd", kData / "lidar/fast_gicp/251370668.pcd", kData / "lidar/fast_gicp/relative.txt"}};
  const RealPair& pair = pairs[GetParam() / 2];
  if (!std::filesystem::exists(pair.source)) GTEST_SKIP() << "no reference data at " << kData;
  const auto source = io::readPointCloud(pair.source).points;
  const auto target = io::readPointCloud(pair.target).points;
  const Pose3 refs[] = {readMatrix(kData / "lidar/small_gicp/T_target_source.txt"), readMatrix(kData / "lidar/fast_gicp/relative.txt")};
  // From the identity, and from 1 m and 10 degrees off the reference.
  const Pose3 init = GetParam() % 2 == 0 ? Pose3::Identity() : refs[0] * makePose(0.6, -0.6, 0.53, 0.0, 0.0, 10.0 * kPi / 180);
  const auto r = registerClouds(source, target, init);
  for (const Pose3& ref : refs) {
    EXPECT_LT((r.target_from_source.translation() - ref.translation()).norm(), 0.05);
    EXPECT_LT(angleBetween(r.target_from_source, ref), 1.0 * kPi / 180);
  }
}

std::string pairName(const ::testing::TestParamInfo<int>& info) {
  static const char* names[] = {"SmallGicpFromIdentity", "SmallGicpFromOffset", "FastGicpFromIdentity", "FastGicpFromOffset"};
  return names[info.param];
}

INSTANTIATE_TEST_SUITE_P(Pairs, RealScanPair, ::testing::Values(0, 1, 2, 3), pairName);

}  // namespace
}  // namespace brigade::odometry
