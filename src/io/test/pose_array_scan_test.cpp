#include <cstring>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brigade/core/error.hpp"
#include "brigade/io/pose_array_scan.hpp"
#include "brigade/testing/testing.hpp"

namespace brigade::io {
namespace {

using ::testing::HasSubstr;

std::string message(std::uint32_t count, std::size_t poses_written, double x = 1.0) {
  std::string b;
  auto u32 = [&](std::uint32_t v) { b.append(reinterpret_cast<const char*>(&v), 4); };
  u32(7);
  u32(100);
  u32(5);
  u32(3);
  b += "map";
  u32(count);
  for (std::size_t i = 0; i < poses_written; ++i) {
    double p[7] = {x, 2.0, 3.0, 0, 0, 0, 1};
    b.append(reinterpret_cast<const char*>(p), sizeof p);
  }
  return b;
}

TEST(PoseArrayScan, ParsesHeaderAndPoints) {
  const auto c = parsePoseArrayScan(message(2, 2), "mem.bin");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.header.frame_id, "map");
  EXPECT_EQ(c.header.stamp.nanoseconds, 100'000'000'005);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(1, 2, 3));
}

TEST(PoseArrayScan, HostileMessagesAreRejected) {
  auto err = [](const std::string& b) {
    try {
      parsePoseArrayScan(b, "mem.bin");
    } catch (const FileError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(err(message(0xffffffffu, 1)), HasSubstr("says 4294967295 poses"));
  EXPECT_THAT(err(message(1, 2)), HasSubstr("bytes after its 1 poses"));
  EXPECT_THAT(err(message(1, 1, std::nan(""))), HasSubstr("non-finite"));
  EXPECT_THAT(err(std::string(6, '\0')), HasSubstr("truncated"));
}

TEST(PoseArrayScan, ReadsTheRealOusterScan) {
  BRIGADE_REQUIRE_DATA("scans/amcl3d_scan_posearray.bin");
  const auto c = readPoseArrayScan(brigade::testing::sharedData("scans/amcl3d_scan_posearray.bin"));
  EXPECT_EQ(c.size(), 25809u);
  for (const auto& p : c.points) ASSERT_LT(p.norm(), 120.0f);  // the OS-1 maximum range
}

}  // namespace
}  // namespace brigade::io
