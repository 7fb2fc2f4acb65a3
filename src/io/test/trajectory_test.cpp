#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brigade/core/angles.hpp"
#include "brigade/core/error.hpp"
#include "brigade/io/trajectory.hpp"
#include "brigade/testing/testing.hpp"

namespace brigade::io {
namespace {

using ::testing::HasSubstr;
using brigade::testing::TempDir;

Trajectory helix(std::size_t n) {
  Trajectory t;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 0.1 * static_cast<double>(i);
    t.stamps.push_back(0.1 * static_cast<double>(i));
    t.poses.push_back(makePose(10 * std::cos(a), 10 * std::sin(a), 0.2 * a, 0.01 * a, -0.02, a + kPi / 2));
  }
  return t;
}

TEST(Trajectory, RoundTripsKittiAndTum) {
  TempDir dir;
  const auto t = helix(40);
  writeKittiTrajectory(dir / "k.txt", t);
  writeTumTrajectory(dir / "t.txt", t);
  const auto k = readKittiTrajectory(dir / "k.txt");
  const auto u = readTumTrajectory(dir / "t.txt");
  ASSERT_EQ(k.size(), 40u);
  ASSERT_EQ(u.size(), 40u);
  EXPECT_FALSE(k.hasStamps());
  for (std::size_t i = 0; i < 40; ++i) {
    EXPECT_TRUE(k.poses[i].isApprox(t.poses[i], 1e-6));
    EXPECT_TRUE(u.poses[i].isApprox(t.poses[i], 1e-6));
    EXPECT_NEAR(u.stamps[i], t.stamps[i], 1e-9);
  }
}

TEST(Trajectory, BadFilesNameTheLine) {
  TempDir dir;
  auto err = [&](const std::string& text, TrajectoryFormat f) {
    std::ofstream(dir / "x.txt") << text;
    try {
      readTrajectory(dir / "x.txt", f);
    } catch (const FileError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(err("# only a comment\n", TrajectoryFormat::Tum), HasSubstr("holds no poses"));
  EXPECT_THAT(err("0 1 2 3 0 0 0 1\n1 2 3\n", TrajectoryFormat::Tum), HasSubstr("line 2: 3 values, a TUM line has 8"));
  EXPECT_THAT(err("0 1 2 3 0 0 0 abc\n", TrajectoryFormat::Tum), HasSubstr("line 1: 'abc' is not a number"));
  EXPECT_THAT(err("0 1 2 3 0 0 0 0\n", TrajectoryFormat::Tum), HasSubstr("zero quaternion"));
  EXPECT_THAT(err("1 1 2 3 0 0 0 1\n0 1 2 3 0 0 0 1\n", TrajectoryFormat::Tum), HasSubstr("before the previous one"));
  EXPECT_THAT(err("1 0 0 nan 0 1 0 0 0 0 1 0\n", TrajectoryFormat::Kitti), HasSubstr("not finite"));
  EXPECT_THAT(err("", TrajectoryFormat::Kitti), HasSubstr("holds no poses"));
  EXPECT_THROW(trajectoryFormatFromName("euroc"), Error);
}

}  // namespace
}  // namespace brigade::io
