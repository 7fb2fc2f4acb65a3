#include "brigade/perception/fire_perception.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "test_images.hpp"

namespace brigade::perception {
namespace {

struct HotDisc {
  Eigen::Vector3d centre;
  double radius_m;
  float celsius;
};

// A front camera (optical z along map +x) at `position`.
Eigen::Isometry3d frontCamera(const Eigen::Vector3d& position) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1,  //
      -1, 0, 0,           //
      0, -1, 0;
  T.translation() = position;
  return T;
}

msgs::ThermalImage render(const CameraModel& cam, const Eigen::Isometry3d& T_map_cam, const std::vector<HotDisc>& discs,
                          std::uint64_t seed) {
  auto img = testing::backgroundImage(cam.width, cam.height, 45.0f, 0.3, seed);
  for (const auto& d : discs) {
    const Eigen::Vector3d q = T_map_cam.inverse() * d.centre;
    const auto px = cam.project(q);
    if (px) testing::paintDisc(img, px->x(), px->y(), cam.intrinsics.fx * d.radius_m / q.z(), d.celsius);
  }
  return img;
}

TEST(FirePerception, ConfirmsTwoNearbyFacadeFiresButNotAMovingExhaust) {
  const CameraModel cam{{400, 400, 160, 120}, 320, 240};
  // The prior map: a facade wall at x in [10, 10.2) and the ground.
  map::GridGeometry g;
  g.origin = Eigen::Vector3d(-2, -6, -0.2);
  g.resolution = 0.2;
  g.size = Eigen::Vector3i(70, 60, 40);
  map::VoxelGrid grid(g, map::CellState::Free);
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x)
        if (x == 60 || z == 0) grid.set({x, y, z}, map::CellState::Occupied);
  FirePerception perception({}, &grid);
  perception.addCamera("front", cam, ThermalCalibration{});
  const Eigen::Vector3d a(10.0, 0.0, 3.0), b(10.0, 0.8, 3.0);
  for (int k = 0; k < 20; ++k) {
    const double t = 0.1 * k;
    const Eigen::Isometry3d T = frontCamera({0.0, -2.0 + 2.0 * t, 3.2});
    const std::vector<HotDisc> scene = {
        {a, 0.15, 150.0f},
        {b, 0.15, 150.0f},
        {{8.0, -2.0 + 1.2 * t, 1.5}, 0.12, 300.0f},  // exhaust of a vehicle driving by
        {{9.9, -1.0, 1.5}, 0.4, 78.0f},              // sun-heated metal: not above the threshold
    };
    auto image = render(cam, T, scene, 100 + k);
    image.header.stamp = Time::fromSeconds(t);
    // LIDAR: the wall, sampled every 5 cm, in the camera frame (identity extrinsic).
    msgs::PointCloud cloud;
    for (double y = -4; y <= 4; y += 0.05)
      for (double z = 1.0; z <= 5.0; z += 0.05) cloud.points.push_back((T.inverse() * Eigen::Vector3d(10.0, y, z)).cast<float>());
    Viewpoint view;
    view.T_map_camera = T;
    RangeInputs in;
    in.cloud = &cloud;
    const auto& frame = perception.process("front", image, view, in);
    EXPECT_EQ(frame.measurements.size(), frame.segmentation.blobs.size());
  }
  const auto det = perception.detections("m600_1");
  ASSERT_EQ(det.size(), 2u);
  for (const auto& d : det) {
    const Eigen::Vector3d truth = (d.position - a).norm() < (d.position - b).norm() ? a : b;
    EXPECT_LT((d.position - truth).norm(), 0.1);
    EXPECT_EQ(d.kind, msgs::FireKind::Facade);
    EXPECT_GT(d.confidence, 0.5);
  }
  EXPECT_GT((det[0].position - det[1].position).norm(), 0.6);

  // A behaviour attacking fire b asks for b's blob, not a's, nor the (larger, hotter) exhaust.
  const auto blob_b = perception.blobOf("front", b);
  ASSERT_TRUE(blob_b);
  const auto& last = *perception.latest("front");
  const auto px_b = cam.project(last.view.T_map_camera.inverse() * b);
  EXPECT_LT((blob_b->centroid - *px_b).norm(), 1.0);
  const auto px_a = cam.project(last.view.T_map_camera.inverse() * a);
  const auto blob_a = perception.blobOf("front", a);
  ASSERT_TRUE(blob_a);
  EXPECT_LT((blob_a->centroid - *px_a).norm(), 1.0);
  EXPECT_TRUE(perception.blobOf("front", std::nullopt));  // any: the largest
  EXPECT_FALSE(perception.blobOf("front", Eigen::Vector3d(10.0, 5.0, 0.5)));  // nothing there
}

TEST(FirePerception, APlateSplitByItsOpeningIsOneFire) {
  // The plate's top and bottom strips (0.6 x 0.15 m) around a 0.3 m opening, 8 m away.
  const CameraModel cam{{400, 400, 160, 120}, 320, 240};
  FirePerception perception;
  perception.addCamera("front", cam, ThermalCalibration{});
  const Eigen::Vector3d plate(8.0, 0.0, 3.0);
  for (int k = 0; k < 15; ++k) {
    const Eigen::Isometry3d T = frontCamera({0.0, -1.0 + 0.15 * k, 3.0});
    auto image = testing::backgroundImage(320, 240, 40.0f, 0.3, 7 + k);
    for (const double dz : {0.225, -0.225}) {
      const auto lo = cam.project(T.inverse() * (plate + Eigen::Vector3d(0, 0.3, dz + 0.075)));
      const auto hi = cam.project(T.inverse() * (plate + Eigen::Vector3d(0, -0.3, dz - 0.075)));
      testing::paintRect(image, static_cast<int>(lo->x()), static_cast<int>(lo->y()), static_cast<int>(hi->x()),
                         static_cast<int>(hi->y()), 110.0f);
    }
    image.header.stamp = Time::fromSeconds(0.1 * k);
    msgs::PointCloud cloud;  // the wall behind, and the plate, at x = 8
    for (double y = -3; y <= 3; y += 0.05)
      for (double z = 1.0; z <= 5.0; z += 0.05) cloud.points.push_back((T.inverse() * Eigen::Vector3d(8.0, y, z)).cast<float>());
    Viewpoint view;
    view.T_map_camera = T;
    RangeInputs in;
    in.cloud = &cloud;
    const auto& frame = perception.process("front", image, view, in);
    ASSERT_EQ(frame.segmentation.blobs.size(), 1u) << "frame " << k;
    ASSERT_EQ(frame.measurements.size(), 1u);
    EXPECT_LT((frame.measurements[0].position - plate).norm(), 0.1);
    // The view's target fire is the whole plate: its centroid is the opening.
    const auto blob = perception.blobOf("front", plate);
    ASSERT_TRUE(blob);
    EXPECT_LT((blob->centroid - *cam.project(T.inverse() * plate)).norm(), 1.5);  // painted on whole pixels
  }
  ASSERT_EQ(perception.tracker().tracks().size(), 1u);
  EXPECT_EQ(perception.detections("m210").size(), 1u);
}

TEST(FirePerception, BadConfigurationAndInputAreErrors) {
  FirePerception perception;
  const CameraModel cam{{400, 400, 160, 120}, 320, 240};
  ThermalCalibration big;
  big.camera = "nadir";
  big.width = 640;
  big.height = 480;
  EXPECT_THROW(perception.addCamera("nadir", cam, big), Error);
  perception.addCamera("front", cam, ThermalCalibration{});
  EXPECT_THROW(perception.addCamera("front", cam, ThermalCalibration{}), Error);
  auto image = testing::backgroundImage(320, 240, 30.0f, 0.0);
  EXPECT_THROW(perception.process("pan_tilt", image, {}, {}), Error);
  EXPECT_THROW(perception.latest("pan_tilt"), Error);
  EXPECT_EQ(perception.latest("front"), nullptr);
  image.at(3, 4) = std::nanf("");
  try {
    perception.process("front", image, {}, {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("thermal camera 'front': temperature at pixel (3, 4) is NaN"), std::string::npos)
        << e.what();
  }
  auto small = testing::backgroundImage(160, 120, 30.0f, 0.0);
  EXPECT_THROW(perception.process("front", small, {}, {}), Error);
}

}  // namespace
}  // namespace brigade::perception
