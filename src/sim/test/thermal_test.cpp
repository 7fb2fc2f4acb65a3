#include <cmath>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "brigade/sim/thermal_camera.hpp"
#include "brigade/sim/world.hpp"

namespace brigade::sim {
namespace {

// Ground, a wall whose front face is the plane x = 5, and a fire plate on it at height 1.5 m.
struct Bench {
  World world;
  std::vector<Fire> fires;
  std::unique_ptr<RayCaster> caster;
  explicit Bench(bool occluder = false, double occluder_y_max = 1.0) {
    world.ambient_celsius = 30;
    world.sky_celsius = -10;
    const auto concrete = world.addMaterial({"concrete", 34.0, 1.0});
    const auto hot = world.addMaterial({"sunlit_metal", 64.0, 0.9});
    world.addSolidBox({-20, -20, -0.1}, {20, 20, 0}, world.addSurface({"ground", concrete, true}));
    world.addSolidBox({5, -5, 0}, {5.2, 5, 4}, world.addSurface({"wall", concrete, true}));
    world.addSolidBox({-3, 4, 0}, {-2, 5, 1}, world.addSurface({"distractor", hot, true}));
    if (occluder) world.addSolidBox({2.5, -1, 0}, {2.7, occluder_y_max, 3}, world.addSurface({"screen", concrete, true}));
    FireSpec spec;
    spec.kind = "facade";
    spec.position = {5.0, 0.0, 1.5};
    spec.normal = {-1, 0, 0};
    fires.push_back(makeFire(spec, FireTargetParams{}));
    caster = std::make_unique<RayCaster>(world.mesh);
  }
  ThermalCamera::Frame render(const ThermalCamera& cam, const Pose3& pose, std::vector<FireAppearance> looks = {}) const {
    if (looks.empty()) looks.resize(fires.size());
    const ThermalScene scene{&world, caster.get(), fires, looks, {}};
    return cam.render(scene, pose, Time{}, 0, "cam_optical");
  }
};

ThermalCameraParams noiseless() {
  ThermalCameraParams p;
  p.noise_celsius = 0;
  p.dead_pixel_fraction = 0;
  return p;
}

Pose3 at(const Eigen::Vector3d& position, double pitch = 0.0, double yaw = 0.0) {
  Pose3 p = Pose3::Identity();
  p.translation() = position;
  p.linear() = rotationFromRollPitchYaw(0.0, pitch, yaw);
  return p;
}

TEST(ThermalCamera, IntrinsicsFollowTheFieldOfView) {
  const ThermalCamera cam(ThermalCameraParams{}, RandomStream(1));
  EXPECT_NEAR(cam.intrinsics().fx, 160.0 / std::tan(16.0 * kPi / 180.0), 1e-9);  // 320 px over 32 deg
  EXPECT_DOUBLE_EQ(cam.intrinsics().cx, 160.0);
  EXPECT_DOUBLE_EQ(cam.intrinsics().cy, 120.0);
}

TEST(ThermalCamera, SeesThePlateAtItsPixelAndTheOpeningInItsCentre) {
  const Bench bench;
  const ThermalCamera cam(noiseless(), RandomStream(1));
  const Pose3 pose = at({0, 0, 1.5});
  const auto frame = bench.render(cam, pose);
  int u, v;
  // A point of the plate outside the 0.3 m opening: 0.22 m to the left of its centre.
  ASSERT_TRUE(cam.project(pose.inverse() * Eigen::Vector3d(5.0, 0.22, 1.5), u, v));
  EXPECT_FLOAT_EQ(frame.image.at(u, v), 110.0f);
  EXPECT_LT(u, 160);  // left in the image is +y
  // The plate spans 0.6 m at 5 m: about 67 pixels; minus the opening.
  const double side_px = cam.intrinsics().fx * 0.6 / 5.0;
  const double opening_px = cam.intrinsics().fx * 0.3 / 5.0;
  EXPECT_NEAR(frame.fire_pixels[0], side_px * side_px - opening_px * opening_px, 0.1 * side_px * side_px);
  // The opening shows the wall behind it.
  ASSERT_TRUE(cam.project(pose.inverse() * Eigen::Vector3d(5.0, 0.0, 1.5), u, v));
  EXPECT_FLOAT_EQ(frame.image.at(u, v), 34.0f);
  // Straight up is sky, and the distractor reads emissivity-weighted.
  const auto up = bench.render(cam, at({0, 0, 1.5}, -kPi / 2));
  EXPECT_FLOAT_EQ(up.image.at(160, 120), -10.0f);
  const auto side = bench.render(cam, at({-2.5, 0, 0.5}, 0.0, kPi / 2));
  EXPECT_NEAR(side.image.at(160, 120), 0.9 * 64 + 0.1 * 30, 1e-3);
}

TEST(ThermalCamera, DoesNotSeeThePlateThroughAWall) {
  const Bench blocked(true);
  const ThermalCamera cam(noiseless(), RandomStream(1));
  const auto frame = blocked.render(cam, at({0, 0, 1.5}));
  EXPECT_EQ(frame.fire_pixels[0], 0);
  for (float c : frame.image.celsius) EXPECT_LT(c, 100.0f);
  // A screen hiding only the right half (y < 0.0) leaves the left half visible, to the pixel.
  const Bench half(true, 0.0);
  const auto partial = half.render(cam, at({0, 0, 1.5}));
  const Pose3 pose = at({0, 0, 1.5});
  int u, v;
  ASSERT_TRUE(cam.project(pose.inverse() * Eigen::Vector3d(5.0, 0.25, 1.5), u, v));
  EXPECT_FLOAT_EQ(partial.image.at(u, v), 110.0f);
  ASSERT_TRUE(cam.project(pose.inverse() * Eigen::Vector3d(5.0, -0.25, 1.5), u, v));
  EXPECT_LT(partial.image.at(u, v), 100.0f);
  EXPECT_GT(partial.fire_pixels[0], 0);
  const int unoccluded = Bench().render(cam, pose).fire_pixels[0];
  EXPECT_NEAR(partial.fire_pixels[0], unoccluded / 2, 0.1 * unoccluded);
}

TEST(ThermalCamera, BehindTheFaceItSeesNothing) {
  const Bench bench;
  const ThermalCamera cam(noiseless(), RandomStream(1));
  const auto frame = bench.render(cam, at({8, 0, 1.5}, 0.0, kPi));  // behind the wall, looking back at it
  EXPECT_EQ(frame.fire_pixels[0], 0);
}

TEST(ThermalCamera, FlameRisesAboveThePlate) {
  Bench bench;
  bench.fires[0].flame = true;
  const ThermalCamera cam(noiseless(), RandomStream(1));
  const Pose3 pose = at({0, 0, 1.5});
  std::vector<FireAppearance> looks(1);
  looks[0].flame_height_m = 0.6;
  looks[0].flame_celsius = 400;
  const auto frame = bench.render(cam, pose, looks);
  int u, v;
  // Above the plate's top edge (1.8 m), on the flame's axis, below its tip (1.95 m).
  ASSERT_TRUE(cam.project(pose.inverse() * Eigen::Vector3d(4.88, 0.0, 1.85), u, v));
  EXPECT_GT(frame.image.at(u, v), 200.0f);
}

TEST(ThermalCamera, NoiseAndDeadPixelsAsConfigured) {
  const Bench bench;
  ThermalCameraParams p;
  p.noise_celsius = 0.5;
  p.dead_pixel_fraction = 0.001;
  const ThermalCamera cam(p, RandomStream(3));
  const auto frame = bench.render(cam, at({0, 0, 1.5}, -kPi / 2));  // uniform sky
  double sum = 0, sq = 0;
  int n = 0, dead = 0;
  for (float c : frame.image.celsius) {
    if (c == -40.0f) {
      ++dead;
      continue;
    }
    sum += c;
    sq += c * c;
    ++n;
  }
  const double mean = sum / n, stddev = std::sqrt(sq / n - mean * mean);
  EXPECT_NEAR(mean, -10.0, 0.02);
  EXPECT_NEAR(stddev, 0.5, 0.02);
  EXPECT_NEAR(dead, 77, 3);  // 0.1 % of 76,800 (a few may coincide)
}

TEST(ThermalCamera, FramesAreIdenticalWhateverTheThreadCount) {
  const Bench bench(true, 0.0);
  const ThermalCamera cam(ThermalCameraParams{}, RandomStream(5));
  std::vector<float> one;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = bench.render(cam, at({0.3, 0.2, 1.4}, 0.05, 0.1)).image.celsius;
  }
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
  EXPECT_EQ(bench.render(cam, at({0.3, 0.2, 1.4}, 0.05, 0.1)).image.celsius, one);
}

}  // namespace
}  // namespace brigade::sim
