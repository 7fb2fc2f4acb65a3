#include <cmath>
#include <cstring>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brigade/core/error.hpp"
#include "brigade/io/files.hpp"
#include "brigade/io/pointcloud_io.hpp"
#include "brigade/testing/testing.hpp"

namespace brigade::io {
namespace {

using ::testing::HasSubstr;
using brigade::testing::sharedData;
using brigade::testing::TempDir;

msgs::PointCloud sampleCloud() {
  msgs::PointCloud c;
  for (int i = 0; i < 50; ++i) {
    c.points.emplace_back(0.5f * i, -0.25f * i, 0.125f * i + 1.0f);
    c.intensity.push_back(static_cast<float>(i) * 2.0f);
    c.ring.push_back(static_cast<std::uint16_t>(i % 16));
    c.time.push_back(static_cast<float>(i) * 1e-3f);
  }
  return c;
}

void expectSameCloud(const msgs::PointCloud& a, const msgs::PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.intensity, b.intensity);
  EXPECT_EQ(a.ring, b.ring);
  EXPECT_EQ(a.time, b.time);
}

std::string errorReading(const std::string& name, const std::string& bytes) {
  TempDir dir;
  std::ofstream(dir / name, std::ios::binary) << bytes;
  try {
    readPointCloud(dir / name);
  } catch (const FileError& e) {
    return e.what();
  }
  return "no error";
}

TEST(PointCloudIo, RoundTripsEveryEncoding) {
  TempDir dir;
  const auto cloud = sampleCloud();
  writePcd(dir / "a.pcd", cloud, PcdEncoding::Ascii);
  writePcd(dir / "b.pcd", cloud, PcdEncoding::Binary);
  writePly(dir / "c.ply", cloud, PlyEncoding::Ascii);
  writePly(dir / "d.ply", cloud, PlyEncoding::BinaryLittleEndian);
  for (const char* f : {"a.pcd", "b.pcd", "c.ply", "d.ply"}) {
    SCOPED_TRACE(f);
    expectSameCloud(readPointCloud(dir / f), cloud);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "a.pcd.tmp"));
}

TEST(PointCloudIo, ReadsBinaryCompressedPcd) {
  // Two points, fields x y z (F4), LZF stream of literal runs only: column-major x0 x1 y0 y1 z0 z1.
  float values[6] = {1, 2, 3, 4, 5, 6};
  std::string raw(reinterpret_cast<const char*>(values), sizeof values);
  std::string lzf;
  lzf += static_cast<char>(raw.size() - 1);  // one literal run of 24 bytes
  lzf += raw;
  std::string header = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary_compressed\n";
  std::uint32_t sizes[2] = {static_cast<std::uint32_t>(lzf.size()), static_cast<std::uint32_t>(raw.size())};
  std::string bytes = header + std::string(reinterpret_cast<const char*>(sizes), 8) + lzf;
  const auto c = parsePcd(bytes, "mem.pcd");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1, 3, 5));
  EXPECT_EQ(c.points[1], Eigen::Vector3f(2, 4, 6));
  // A back-reference before the start of the output is corrupt data, not a crash.
  std::string bad = header + std::string(reinterpret_cast<const char*>(sizes), 8);
  bad += std::string("\xE0\xFF\x10", 3) + std::string(lzf.size() - 3, '\0');
  EXPECT_THROW(parsePcd(bad, "mem.pcd"), FileError);
}

TEST(PointCloudIo, NonFinitePointsAreRejectedOrDropped) {
  const std::string pcd = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\nnan 0 0\n4 5 inf\n";
  EXPECT_THAT(errorReading("n.pcd", pcd), HasSubstr("point 1 has a non-finite coordinate"));
  const auto kept = parsePcd(pcd, "n.pcd", {.non_finite = NonFinitePoints::Drop});
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept.points[0], Eigen::Vector3f(1, 2, 3));
}

TEST(PointCloudIo, HostilePcdHeadersAreRejected) {
  const std::string base = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  EXPECT_THAT(errorReading("a.pcd", "hello\n"), HasSubstr("not a PCD file"));
  EXPECT_THAT(errorReading("a.pcd", base + "WIDTH 1000000\nHEIGHT 1\nPOINTS 1000000\nDATA binary\nabc"),
              HasSubstr("only 3 bytes follow"));
  EXPECT_THAT(errorReading("a.pcd", base + "WIDTH 4294967296\nHEIGHT 4294967296\nDATA binary\n"),
              HasSubstr("overflow"));
  EXPECT_THAT(errorReading("a.pcd", base + "WIDTH 2\nHEIGHT 1\nPOINTS 3\nDATA binary\n"),
              HasSubstr("POINTS 3 differs from WIDTH x HEIGHT"));
  EXPECT_THAT(errorReading("a.pcd", "FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2\n"),
              HasSubstr("no x, y and z"));
  EXPECT_THAT(errorReading("a.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n"),
              HasSubstr("3 FIELDS but 2 SIZE"));
  EXPECT_THAT(errorReading("a.pcd", base + "WIDTH 1\nPOINTS 1\nDATA ascii\n1 2\n"),
              HasSubstr("point 0 has 2 values"));
  EXPECT_THAT(errorReading("a.pcd", base + "WIDTH 2\nPOINTS 2\nDATA ascii\n1 2 3\n"),
              HasSubstr("ends after 1 of 2 points"));
  EXPECT_THAT(errorReading("a.pcd", base + "WIDTH 1\nPOINTS 1\nDATA zip\n"), HasSubstr("DATA 'zip'"));
  EXPECT_THAT(errorReading("a.pcd", "FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nDATA ascii\n"),
              HasSubstr("TYPE F needs SIZE 4 or 8"));
  EXPECT_THAT(errorReading("a.pcd", base + "WIDTH 1\n"), HasSubstr("ends before its DATA line"));
  EXPECT_THAT(errorReading("a.xyz", "1 2 3\n"), HasSubstr("unknown point cloud extension"));
  EXPECT_THAT(errorReading("a.pcd", base + "WIDTH 1\nPOINTS 1\nDATA binary_compressed\n\x10\0\0\0"),
              HasSubstr("shorter than its 8-byte size header"));
}

TEST(PointCloudIo, HostilePlyFilesAreRejected) {
  const std::string head = "ply\nformat binary_little_endian 1.0\n";
  EXPECT_THAT(errorReading("a.ply", "plx\n"), HasSubstr("no 'ply' magic"));
  EXPECT_THAT(errorReading("a.ply", head + "element vertex 99999999999\nproperty float x\nproperty float y\nproperty float z\nend_header\n"),
              HasSubstr("only 0 bytes follow"));
  EXPECT_THAT(errorReading("a.ply", head + "element vertex 1\nproperty float x\nend_header\n"),
              HasSubstr("no x, y and z"));
  EXPECT_THAT(errorReading("a.ply", head + "element vertex 1\nproperty quad x\n"),
              HasSubstr("unknown PLY property type 'quad'"));
  EXPECT_THAT(errorReading("a.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n"),
              HasSubstr("ends after 1 of 2 vertices"));
  EXPECT_THAT(errorReading("a.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n3 0 1 2\n"),
              HasSubstr("no vertex element"));
  EXPECT_THAT(errorReading("a.ply", "ply\nelement vertex 0\nend_header\n"), HasSubstr("no format line"));
}

TEST(PointCloudIo, PlySkipsElementsBeforeTheVerticesAndSwapsBigEndian) {
  std::string bytes = "ply\nformat binary_big_endian 1.0\nelement camera 1\nproperty list uchar float k\n"
                      "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  bytes += '\x02';
  bytes += std::string(8, '\0');  // two floats of the camera list
  for (float f : {1.5f, -2.0f, 8.0f}) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    for (int s = 24; s >= 0; s -= 8) bytes += static_cast<char>((u >> s) & 0xff);
  }
  const auto c = parsePly(bytes, "mem.ply");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1.5f, -2.0f, 8.0f));
}

TEST(PointCloudIo, ReadsTheSmallGicpPlyScans) {
  BRIGADE_REQUIRE_DATA("lidar/small_gicp/source.ply");
  // The data README says 69,792 points each; the target's header says 69,088 (the fast_gicp
  // target has the same count), and that is what the file holds.
  const std::pair<const char*, std::size_t> files[] = {{"lidar/small_gicp/source.ply", 69792},
                                                       {"lidar/small_gicp/target.ply", 69088}};
  for (const auto& [f, n] : files) {
    const auto c = readPly(sharedData(f));
    EXPECT_EQ(c.size(), n) << f;
    EXPECT_TRUE(c.hasIntensity()) << "scalar_intensity is the intensity column";
    EXPECT_TRUE(c.consistent());
  }
}

TEST(PointCloudIo, ReadsTheFastGicpPcdScans) {
  BRIGADE_REQUIRE_DATA("lidar/fast_gicp/251370668.pcd");
  const auto target = readPcd(sharedData("lidar/fast_gicp/251370668.pcd"));
  EXPECT_EQ(target.size(), 69088u);
  EXPECT_TRUE(target.hasIntensity());
  const auto source = readPcd(sharedData("lidar/fast_gicp/251371071.pcd"));
  EXPECT_EQ(source.size(), 69792u);
  // A scan from a car-mounted LIDAR: points spread over tens of metres, none absurd.
  float max_range = 0;
  for (const auto& p : source.points) max_range = std::max(max_range, p.norm());
  EXPECT_GT(max_range, 10.0f);
  EXPECT_LT(max_range, 200.0f);
}

}  // namespace
}  // namespace brigade::io
