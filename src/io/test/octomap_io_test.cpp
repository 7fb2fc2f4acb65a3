#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brigade/core/error.hpp"
#include "brigade/io/files.hpp"
#include "brigade/io/octomap_io.hpp"
#include "brigade/testing/testing.hpp"

namespace brigade::io {
namespace {

using ::testing::HasSubstr;
using brigade::testing::sharedData;
using brigade::testing::TempDir;

std::string errorOf(const std::string& bytes) {
  try {
    parseOctomap(bytes, "mem.bt");
  } catch (const FileError& e) {
    return e.what();
  }
  return "no error";
}

TEST(OctomapIo, RoundTripsOccupiedAndFreeCells) {
  TempDir dir;
  std::vector<Eigen::Vector3d> occ, fre;
  for (int i = 0; i < 20; ++i) occ.emplace_back(0.05 + 0.1 * i, 0.05, 0.05);
  for (int i = 0; i < 5; ++i) fre.emplace_back(0.05 + 0.1 * i, 1.05, 0.05);
  writeOctomap(dir / "t.bt", 0.1, occ, fre);
  const auto leaves = readOctomap(dir / "t.bt");
  EXPECT_DOUBLE_EQ(leaves.resolution, 0.1);
  EXPECT_EQ(leaves.occupiedCellCount(), 20u);
  std::size_t free_cells = 0;
  for (const auto& l : leaves.free) free_cells += static_cast<std::size_t>(std::llround(std::pow(l.size / 0.1, 3)));
  EXPECT_EQ(free_cells, 5u);
  Eigen::Vector3d lo, hi;
  leaves.occupiedBounds(lo, hi);
  EXPECT_NEAR(lo.x(), 0.0, 1e-6);
  EXPECT_NEAR(hi.x(), 2.0, 1e-6);
}

TEST(OctomapIo, HostileFilesAreRejected) {
  const std::string head = "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.1\ndata\n";
  EXPECT_THAT(errorOf("hello"), HasSubstr("not an OctoMap binary tree"));
  EXPECT_THAT(errorOf("# Octomap OcTree file\nid OcTree\n"), HasSubstr(".ot"));
  EXPECT_THAT(errorOf(head), HasSubstr("truncated"));
  EXPECT_THAT(errorOf("# Octomap OcTree binary file\nid ColorOcTree\nsize 1\nres 0.1\ndata\n\0\0"),
              HasSubstr("'ColorOcTree' is not OcTree"));
  EXPECT_THAT(errorOf("# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0\ndata\n"), HasSubstr("resolution 0"));
  EXPECT_THAT(errorOf("# Octomap OcTree binary file\nid OcTree\nsize 1\nres nan\ndata\n"), HasSubstr("resolution nan"));
  EXPECT_THAT(errorOf("# Octomap OcTree binary file\nid OcTree\nres 0.1\n"), HasSubstr("before its 'data' line"));
  // Every child "has children", all the way down: deeper than 16 levels.
  EXPECT_THAT(errorOf(head + std::string(2000, '\xff')), HasSubstr("deeper than the 16 levels"));
  // Node count in the header does not match the data (root with one occupied child = 2 nodes).
  EXPECT_THAT(errorOf(head + std::string("\x02\x00", 2)), HasSubstr("header says 1 nodes, the data holds 2"));
}

struct MapFacts {
  const char* file;
  double resolution;
  std::size_t leaves, cells;
  Eigen::Vector3d min, max;
};

class RealMaps : public ::testing::TestWithParam<MapFacts> {};

TEST_P(RealMaps, CountsAndBoundsMatchTheDataReadme) {
  const auto& f = GetParam();
  BRIGADE_REQUIRE_DATA(f.file);
  const auto m = readOctomap(sharedData(f.file));
  EXPECT_DOUBLE_EQ(m.resolution, f.resolution);
  EXPECT_EQ(m.occupied.size(), f.leaves);
  EXPECT_EQ(m.occupiedCellCount(), f.cells);
  Eigen::Vector3d lo, hi;
  m.occupiedBounds(lo, hi);
  // The README quotes the bounds to the resolution.
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(lo[k], f.min[k], f.resolution / 2) << "axis " << k;
    EXPECT_NEAR(hi[k], f.max[k], f.resolution / 2) << "axis " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(
    SharedData, RealMaps,
    ::testing::Values(MapFacts{"maps/mbzirc_challenge3.bt", 0.2, 137342, 148633, {-31.8, -21.6, -0.2}, {36.4, 26.6, 20.0}},
                      MapFacts{"maps/amcl3d_indoor.bt", 0.05, 179551, 180503, {-17.35, -9.5, -1.4}, {8.75, 9.7, 6.25}},
                      // The data README gives no figures for this map; these are what liboctomap
                      // 1.9.7 iterates, measured here.
                      MapFacts{"maps/catec_indoor.bt", 0.05, 185382, 186551, {-15.2, -13.35, -1.2}, {9.55, 10.45, 4.75}}),
    [](const ::testing::TestParamInfo<MapFacts>& info) {
      return std::filesystem::path(info.param.file).stem().string();
    });

}  // namespace
}  // namespace brigade::io
