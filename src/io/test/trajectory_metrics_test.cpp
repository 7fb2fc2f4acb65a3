#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brigade/core/angles.hpp"
#include "brigade/core/error.hpp"
#include "brigade/core/random.hpp"
#include "brigade/io/trajectory_metrics.hpp"
#include "brigade/testing/testing.hpp"

namespace brigade::io {
namespace {

using brigade::testing::sharedData;

Trajectory track(std::size_t n) {
  Trajectory t;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 0.05 * static_cast<double>(i);
    t.stamps.push_back(static_cast<double>(i));
    t.poses.push_back(makePose(20 * std::cos(a), 12 * std::sin(2 * a), 0.5 * std::sin(a), 0, 0, a));
  }
  return t;
}

TEST(Statistics, FollowNumpy) {
  const auto s = errorStatistics({1, 4, 2, 3});
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(s.sse, 30);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(errorStatistics({3, 1, 2}).median, 2);
}

TEST(Ape, AlignmentRemovesARigidMotionExactly) {
  const auto ref = track(200);
  Trajectory est = ref;
  const Pose3 offset = makePose(5, -3, 2, 0.1, -0.2, 0.7);
  for (auto& p : est.poses) p = offset * p;
  const auto aligned = absolutePoseError(ref, est, AlignMode::SE3);
  EXPECT_LT(aligned.stats.max, 1e-9);
  EXPECT_TRUE(aligned.alignment.rotation.isApprox(offset.linear().transpose(), 1e-9));
  const auto raw = absolutePoseError(ref, est, AlignMode::None);
  EXPECT_GT(raw.stats.mean, 1.0);
  // Sim(3) recovers a scale too.
  Trajectory scaled = ref;
  for (auto& p : scaled.poses) p.translation() *= 0.5;
  EXPECT_NEAR(absolutePoseError(ref, scaled, AlignMode::Sim3).alignment.scale, 2.0, 1e-9);
  EXPECT_THROW(absolutePoseError(ref, track(10), AlignMode::SE3), Error);
}

TEST(Ape, DegenerateTrajectoryIsAnError) {
  Trajectory line;
  for (int i = 0; i < 10; ++i) line.poses.push_back(makePose(i, 0, 0));
  EXPECT_THROW(absolutePoseError(line, line, AlignMode::SE3), Error);
}

TEST(Rpe, PairsAreTakenByPathLengthOnTheEstimate) {
  Trajectory t;
  for (int i = 0; i < 11; ++i) t.poses.push_back(makePose(i, 0, 0));  // 1 m steps
  const auto r = relativePoseError(t, t, 3.0);
  // Path reaches 3 m at indices 3, 6, 9: pairs (3,6), (6,9).
  ASSERT_EQ(r.pairs.size(), 2u);
  EXPECT_EQ(r.pairs[0], (std::pair<std::size_t, std::size_t>{3, 6}));
  EXPECT_EQ(r.pairs[1], (std::pair<std::size_t, std::size_t>{6, 9}));
  EXPECT_LT(r.stats.max, 1e-12);
  EXPECT_THROW(relativePoseError(t, t, 100.0), Error);
}

TEST(Rpe, ConstantDriftGivesAConstantRelativeError) {
  const auto ref = track(300);
  Trajectory est = ref;
  for (std::size_t i = 0; i < est.size(); ++i) {
    est.poses[i] = est.poses[i] * makePose(0, 0, 0.001 * static_cast<double>(i));
  }
  // Body-frame z drift grows 1 mm per pose: between poses i and j the error is |j - i| mm.
  const auto r = relativePoseError(ref, est, 5.0);
  for (std::size_t k = 0; k < r.pairs.size(); ++k) {
    const double expected = 0.001 * static_cast<double>(r.pairs[k].second - r.pairs[k].first);
    EXPECT_NEAR(r.errors[k], expected, 1e-9);
  }
}

TEST(Association, MatchesNearestStampsWithinTheLimit) {
  Trajectory ref = track(100), est = track(100);
  // Estimate at half the rate and offset by 5 ms: each of its stamps finds a reference stamp.
  Trajectory sparse;
  for (std::size_t i = 0; i < est.size(); i += 2) {
    sparse.stamps.push_back(est.stamps[i] + 0.005);
    sparse.poses.push_back(est.poses[i]);
  }
  auto [r, e] = associateByTime(ref, sparse);
  EXPECT_EQ(r.size(), 50u);
  EXPECT_EQ(e.size(), 50u);
  EXPECT_DOUBLE_EQ(r.stamps[3], 6.0);
  for (auto& s : sparse.stamps) s += 0.02;  // now 25 ms off: nothing within 10 ms
  EXPECT_THROW(associateByTime(ref, sparse), Error);
}

// The evo figures quoted in ../shared/data/README.md for KITTI 00 with the ORB-SLAM2 estimate.
TEST(EvoReference, Kitti00OrbApeAndRpe) {
  BRIGADE_REQUIRE_DATA("eval/kitti00/KITTI_00_ORB.txt");
  const auto ref = readKittiTrajectory(sharedData("eval/kitti00/KITTI_00_gt.txt"));
  const auto est = readKittiTrajectory(sharedData("eval/kitti00/KITTI_00_ORB.txt"));
  const auto ape = absolutePoseError(ref, est, AlignMode::SE3);
  EXPECT_NEAR(ape.stats.rmse, 1.3034, 1.3034 * 1e-3);
  EXPECT_NEAR(ape.stats.mean, 1.1570, 1.1570 * 1e-3);
  EXPECT_NEAR(ape.stats.median, 1.0656, 1.0656 * 1e-3);
  EXPECT_NEAR(ape.stats.max, 3.5879, 3.5879 * 1e-3);
  const auto rpe = relativePoseError(ref, est, 10.0);
  EXPECT_NEAR(rpe.stats.rmse, 0.22626, 0.22626 * 1e-3);
  EXPECT_NEAR(rpe.stats.mean, 0.16902, 0.16902 * 1e-3);
}

}  // namespace
}  // namespace brigade::io
