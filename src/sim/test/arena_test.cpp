#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brigade/core/error.hpp"
#include "brigade/sim/arena.hpp"
#include "brigade/testing/testing.hpp"

namespace brigade::sim {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kArena = std::filesystem::path(BRIGADE_SOURCE_DIR) / "scenarios/mbzirc2020_c3/arena.yaml";

TEST(Arena, DefaultArenaBuilds) {
  const auto spec = loadArenaSpec(kArena);
  const World w = buildWorld(spec, kArena);
  EXPECT_GT(w.solids.size(), 40u);
  EXPECT_EQ(w.mesh.size(), w.solids.size() * 12);  // every solid is a box of 12 triangles
  // Inside a tower slab, inside a wall, on the ground: solid.
  EXPECT_TRUE(w.insideSolid({5.0, 5.0, 5.1}));
  EXPECT_TRUE(w.insideSolid({5.0, 0.7, 3.0}));
  EXPECT_TRUE(w.insideSolid({0.0, 0.0, -0.05}));
  // The entrance of the annex (2.0-3.6 m along its south wall from x = -10.3) is open to 2.4 m.
  EXPECT_FALSE(w.insideSolid({-7.5, 0.7, 1.0}));
  EXPECT_TRUE(w.insideSolid({-7.5, 0.7, 2.8}));
  // A UAV window on the first floor of the tower, south side.
  EXPECT_FALSE(w.insideSolid({4.9, 0.7, 7.0}));
  // Corners close: the south-east corner of the tower is solid.
  EXPECT_TRUE(w.insideSolid({10.55, 0.65, 4.0}));
  // Inside the tower, between slabs: free.
  EXPECT_FALSE(w.insideSolid({2.0, 2.0, 7.0}));
}

std::string errorOf(const std::string& yaml) {
  brigade::testing::TempDir dir;
  const auto file = dir / "arena.yaml";
  std::ofstream(file) << yaml;
  try {
    buildWorld(loadArenaSpec(file), file);
  } catch (const FileError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Arena, BadDescriptionsAreRejected) {
  EXPECT_THAT(errorOf("colour: red\n"), HasSubstr("arena.yaml: line 1: key 'colour': unknown key"));
  EXPECT_THAT(errorOf("boxes:\n  - {name: b, min: [0, 0, 0], max: [1, 1, 1], material: cheese}\n"),
              HasSubstr("box 'b': unknown material 'cheese'"));
  EXPECT_THAT(errorOf("boxes:\n  - {name: b, min: [0, 0, 0], max: [1, -1, 1]}\n"), HasSubstr("'boxes[0].max': must exceed min"));
  EXPECT_THAT(errorOf("walls:\n  - {name: w, from: [0, 0], to: [3, 3]}\n"), HasSubstr("walls must run along x or y"));
  EXPECT_THAT(errorOf("walls:\n  - name: w\n    from: [0, 0]\n    to: [3, 0]\n    openings: [{name: o, at: 2.5, width: 1}]\n"),
              HasSubstr("opening 'o' ends 3.5 m along a 3 m wall"));
  EXPECT_THAT(errorOf("boxes:\n  - {name: far, min: [100, 0, 0], max: [101, 1, 1]}\n"), HasSubstr("box 'far' reaches outside the arena bounds"));
  EXPECT_THAT(errorOf("materials:\n  - {name: lava, celsius: 5000}\n"), HasSubstr("'materials[0].celsius': value 5000 is out of range [-40, 1000]"));
}

}  // namespace
}  // namespace brigade::sim
