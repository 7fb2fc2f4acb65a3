// LOAM on the arena's geometry with exact kinematic poses (the simulator's LIDAR model and ray
// caster, no vehicle dynamics): a UAV climbing straight up from its take-off point. This is the
// case that showed planes fitted to one ring's arc on the ground (any plane through the arc fits)
// tilting the estimate by 0.03 rad per metre climbed.
#include <filesystem>

#include <gtest/gtest.h>

#include "brigade/odometry/lidar_odometry.hpp"
#include "brigade/sim/arena.hpp"
#include "brigade/sim/lidar.hpp"
#include "brigade/sim/ray_caster.hpp"

namespace brigade {
namespace {

TEST(OdometryKinematic, AVerticalClimbKeepsItsAttitudeAndHeight) {
  const auto file = std::filesystem::path(BRIGADE_SOURCE_DIR) / "scenarios/mbzirc2020_c3/arena.yaml";
  const auto world = sim::buildWorld(sim::loadArenaSpec(file), file);
  sim::RayCaster caster(world.mesh);
  sim::LidarModel lidar({});
  const Pose3 mount = makePose(0, 0, 0.3);
  // From rest to 1.5 m/s up in one second, then 2.5 s more: 4.5 m.
  auto truth = [](double t) { return makePose(-1, -12, t < 1 ? 0.75 * t * t : 0.75 + 1.5 * (t - 1), 0, 0, 1.5708); };
  odometry::LidarOdometry odom({}, mount, truth(0));
  for (int k = 0; k < 35; ++k) {
    const double t0 = 0.1 * k;
    const auto cloud = lidar.scan(caster, [&](double dt) { return truth(t0 + dt) * mount; }, Time::fromSeconds(t0),
                                  RandomStream(1).child(static_cast<std::uint64_t>(k)), "lidar");
    const auto est = odom.process(cloud, t0);
    const auto rpy = rollPitchYawOf(est.pose.linear());
    EXPECT_LT(std::abs(rpy.roll), 0.015) << "scan " << k;
    EXPECT_LT(std::abs(rpy.pitch), 0.015) << "scan " << k;
    EXPECT_LT((est.pose.translation() - truth(t0).translation()).norm(), 0.06) << "scan " << k;
  }
}

}  // namespace
}  // namespace brigade
