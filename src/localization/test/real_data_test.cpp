// The real OS-1 scan against the real indoor map (amcl3d's data; ../shared/data README): the
// reference pose of the data README, about x 2.6, y 1.4, z 1.1, yaw 0.19 rad, roll/pitch zero.
#include <filesystem>

#include <gtest/gtest.h>

#include "brigade/core/angles.hpp"
#include "brigade/io/octomap_io.hpp"
#include "brigade/io/pose_array_scan.hpp"
#include "brigade/localization/scan_localization.hpp"

namespace brigade::localization {
namespace {

const std::filesystem::path kData(BRIGADE_SHARED_DATA);
const Pose4 kReference{2.6, 1.4, 1.1, 0.19};

struct RealData {
  map::VoxelGrid grid;
  map::LikelihoodGrid likelihood;
  msgs::PointCloud cloud;
};

const RealData* realData() {
  static const std::unique_ptr<RealData> data = []() -> std::unique_ptr<RealData> {
    const auto map_file = kData / "maps/amcl3d_indoor.bt";
    const auto scan_file = kData / "scans/amcl3d_scan_posearray.bin";
    if (!std::filesystem::exists(map_file) || !std::filesystem::exists(scan_file)) return nullptr;
    auto d = std::make_unique<RealData>();
    d->grid = map::voxelGridFromOctomap(io::readOctomap(map_file));
    d->likelihood = map::LikelihoodGrid::build(d->grid, 0.05);
    d->cloud = io::readPoseArrayScan(scan_file);
    return d;
  }();
  return data.get();
}

void expectNearReference(const ScanLocalizationResult& r) {
  EXPECT_LT(std::hypot(r.pose.x - kReference.x, r.pose.y - kReference.y, r.pose.z - kReference.z), 0.15)
      << r.pose.x << " " << r.pose.y << " " << r.pose.z;
  EXPECT_LT(std::abs(angleDifference(r.pose.yaw, kReference.yaw)), 0.05) << r.pose.yaw;
  EXPECT_GT(r.score, 0.3);
}

TEST(RealData, ConvergesFromAGuessOneMetreAndAThirdOfARadianOff) {
  const auto* d = realData();
  if (!d) GTEST_SKIP() << "../shared/data (amcl3d_indoor.bt, amcl3d_scan_posearray.bin) is absent";
  LocalizerParams p;
  p.sigma_m = 0.05;
  Localizer loc(d->grid, d->likelihood, p, RandomStream(1).child("localize"));
  const auto scan = prepareScan(d->cloud, 0, 0, p);
  ScanLocalizationOptions o;
  o.init = {kReference.x + 0.8, kReference.y - 0.6, kReference.z, kReference.yaw + 0.3};
  expectNearReference(localizeScan(loc, scan, o));
}

TEST(RealData, GlobalSearchInTheBoxFindsIt) {
  const auto* d = realData();
  if (!d) GTEST_SKIP() << "../shared/data (amcl3d_indoor.bt, amcl3d_scan_posearray.bin) is absent";
  LocalizerParams p;
  p.sigma_m = 0.05;
  Localizer loc(d->grid, d->likelihood, p, RandomStream(1).child("localize"));
  const auto scan = prepareScan(d->cloud, 0, 0, p);
  ScanLocalizationOptions o;
  o.global = true;
  o.box = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3, 3, 3));
  expectNearReference(localizeScan(loc, scan, o));
}

}  // namespace
}  // namespace brigade::localization
