#include <gtest/gtest.h>

#include "brigade/core/error.hpp"
#include "brigade/io/octomap_io.hpp"
#include "brigade/sim/ray_caster.hpp"
#include "brigade/testing/testing.hpp"

namespace brigade::sim {
namespace {

TriangleMesh unitCube() {
  TriangleMesh m;
  m.addBox({0, 0, 0}, {1, 1, 1}, 7);
  return m;
}

TEST(RayCaster, HitsTheNearFaceWithItsNormal) {
  const RayCaster caster(unitCube());
  const auto h = caster.cast(Ray{{-2, 0.5f, 0.5f}, {1, 0, 0}});
  ASSERT_TRUE(h.hit());
  EXPECT_FLOAT_EQ(h.t, 2.0f);
  EXPECT_EQ(h.surface, 7u);
  EXPECT_TRUE(h.normal.isApprox(Eigen::Vector3f(-1, 0, 0)));
  EXPECT_FALSE(caster.cast(Ray{{-2, 0.5f, 0.5f}, {-1, 0, 0}}).hit());
  EXPECT_FALSE(caster.cast(Ray{{-2, 0.5f, 0.5f}, {1, 0, 0}, 0.0f, 1.5f}).hit());  // beyond t_max
  EXPECT_TRUE(caster.occluded({-1, 0.5f, 0.5f}, {2, 0.5f, 0.5f}));
  EXPECT_FALSE(caster.occluded({-1, 0.5f, 0.5f}, {-0.5f, 0.5f, 0.5f}));
  EXPECT_THROW(RayCaster(TriangleMesh{}), Error);
}

TEST(RayCaster, BatchesGiveTheSameAnswersAsSingleRays) {
  const RayCaster caster(unitCube());
  std::vector<Ray> rays;
  for (int i = 0; i < 1000; ++i) {
    const float a = 0.0123f * static_cast<float>(i);
    rays.push_back(Ray{{0.5f, 0.5f, 0.5f}, {std::cos(a), std::sin(a), 0.3f * std::sin(3 * a)}});
  }
  std::vector<RayHit> hits(rays.size());
  caster.cast(rays, hits);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    // Packets and single rays may pick different triangles of one face on a shared edge.
    const auto one = caster.cast(rays[i]);
    ASSERT_EQ(hits[i].surface, one.surface) << i;
    ASSERT_NEAR(hits[i].t, one.t, 1e-5f) << i;
  }
}

TEST(RayCaster, GreedyMeshOfVoxelsIsExactAndSmall) {
  // A 4 x 3 x 2 block of 0.5 m cells: 6 big quads, not 24 x 12 voxel triangles.
  io::OctomapLeaves leaves;
  leaves.resolution = 0.5;
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < 2; ++z) leaves.occupied.push_back({Eigen::Vector3d(0.25 + 0.5 * x, 0.25 + 0.5 * y, 0.25 + 0.5 * z), 0.5});
  const World w = worldFromOctomap(leaves);
  EXPECT_EQ(w.mesh.size(), 12u);
  EXPECT_EQ(w.solids.size(), 2u);  // one merged box per z layer
  const RayCaster caster(w.mesh);
  const auto h = caster.cast(Ray{{1.1f, 0.7f, 5.0f}, {0, 0, -1}});
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.t, 4.0f, 1e-5f);
  EXPECT_TRUE(w.insideSolid({1.9, 1.4, 0.9}));
}

TEST(RayCaster, ArenaOctomapBecomesAFewThousandQuads) {
  BRIGADE_REQUIRE_DATA("maps/mbzirc_challenge3.bt");
  const World w = worldFromOctomap(io::readOctomap(brigade::testing::sharedData("maps/mbzirc_challenge3.bt")));
  // 148,633 cells would be 1.8 M triangles as separate cubes.
  EXPECT_LT(w.mesh.size(), 200000u);
  const RayCaster caster(w.mesh);
  // The map has no ground (free space and the floor are mostly unknown), so look at the tower's
  // west wall (x about -0.2) from the west, between the first two slabs.
  int on_wall = 0;
  for (float y : {2.0f, 3.5f, 5.0f, 6.5f, 8.0f, 9.5f}) {
    const auto h = caster.cast(Ray{{-20, y, 7.1f}, {1, 0, 0}});
    if (h.hit() && std::abs(-20.0f + h.t - (-0.2f)) < 0.5f) ++on_wall;
  }
  EXPECT_GE(on_wall, 4);
}

}  // namespace
}  // namespace brigade::sim
