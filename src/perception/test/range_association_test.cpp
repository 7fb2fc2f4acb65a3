#include "brigade/perception/range_association.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "test_images.hpp"

namespace brigade::perception {
namespace {

using testing::backgroundImage;
using testing::paintDisc;

CameraModel camera320() { return CameraModel{{400.0, 400.0, 160.0, 120.0}, 320, 240}; }

// The LIDAR frame is REP 103 (x forward, y left, z up); the camera sits 0.1 m below and 0.05 m to
// the right of the LIDAR, looking forward, pitched down by 5 degrees.
Eigen::Isometry3d cameraFromLidar() {
  Eigen::Matrix3d optical_from_body;
  optical_from_body << 0, -1, 0,  // x right  = -y left
      0, 0, -1,                   // y down   = -z up
      1, 0, 0;                    // z forward = x forward
  const Eigen::Matrix3d pitch = Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Isometry3d T_lidar_camera = Eigen::Isometry3d::Identity();
  T_lidar_camera.linear() = pitch * optical_from_body.transpose();
  T_lidar_camera.translation() = Eigen::Vector3d(0.0, -0.05, -0.1);
  return T_lidar_camera.inverse();
}

TEST(CameraModel, ProjectsAndCastsRays) {
  const auto cam = camera320();
  const Eigen::Vector3d p(0.5, -0.25, 4.0);
  const auto px = cam.project(p);
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->x(), 160 + 400 * 0.125, 1e-12);
  EXPECT_NEAR(px->y(), 120 - 400 * 0.0625, 1e-12);
  EXPECT_TRUE((cam.ray(*px) * 4.0 - p).norm() < 1e-12);
  EXPECT_FALSE(cam.project({0, 0, -1}));
}

// A wall 8 m ahead of the LIDAR (x = 8), a fire painted where a wall point projects, the wall
// scanned by 16 rings x 1024 columns, plus far returns through a gap beside the fire.
struct WallScene {
  CameraModel cam = camera320();
  Eigen::Isometry3d T_cl = cameraFromLidar();
  Eigen::Vector3d fire_lidar{8.0, 0.4, 0.3};
  msgs::PointCloud cloud;
  Segmentation seg;

  WallScene() {
    for (int ring = 0; ring < 16; ++ring) {
      const double el = (-16.6 + ring * 33.2 / 15) * M_PI / 180;
      for (int col = 0; col < 1024; ++col) {
        const double az = -M_PI + col * 2 * M_PI / 1024;
        const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
        if (d.x() < 0.2) continue;
        cloud.points.push_back((d * (8.0 / d.x())).cast<float>());
      }
    }
    // A dense patch on the fire, as a scan moving past it would leave, and a far return.
    for (int i = -3; i <= 3; ++i)
      for (int j = -3; j <= 3; ++j)
        cloud.points.push_back(Eigen::Vector3f(8.0f, 0.4f + 0.03f * i, 0.3f + 0.03f * j));
    cloud.points.push_back(Eigen::Vector3f(20.0f, 1.0f, 0.75f));  // through a gap, behind
    cloud.points.push_back(Eigen::Vector3f(3.0f, 0.15f, 0.11f));   // a stray return in front
    auto img = backgroundImage(320, 240, 30.0f, 0.0);
    const auto px = cam.project(T_cl * fire_lidar);
    paintDisc(img, px->x(), px->y(), 8.0, 150.0f);
    seg = segmentAbove(img, 100.0);
  }
};

TEST(RangeAssociation, LidarRangeWithAKnownExtrinsic) {
  WallScene s;
  ASSERT_EQ(s.seg.blobs.size(), 1u);
  const auto r = lidarRange(s.seg.blobs[0], s.seg, s.cam, s.cloud, s.T_cl);
  ASSERT_TRUE(r);
  EXPECT_GE(r->points, 10);
  const double truth = (s.T_cl * s.fire_lidar).norm();
  EXPECT_NEAR(r->range_m, truth, 0.05);  // the blob spans about +-0.16 m of wall around the fire

  Viewpoint view;  // camera at the map origin
  view.T_map_camera = s.T_cl.inverse();  // map = LIDAR frame
  view.position_covariance.setZero();
  RangeInputs in;
  in.cloud = &s.cloud;
  in.T_camera_lidar = s.T_cl;
  const auto m = measureBlob(s.seg.blobs[0], s.seg, s.cam, view, in);
  EXPECT_EQ(m.source, RangeSource::Lidar);
  EXPECT_LT((m.position - s.fire_lidar).norm(), 0.06);
}

TEST(RangeAssociation, WrongExtrinsicMissesTheBlob) {
  WallScene s;
  Eigen::Isometry3d wrong = s.T_cl;
  wrong.translation() += Eigen::Vector3d(0.0, 3.0, 0.0);  // 3 m off: the points land elsewhere
  EXPECT_FALSE(lidarRange(s.seg.blobs[0], s.seg, s.cam, s.cloud, wrong));
}

// A wall of voxels at x in [10, 10.2), from y = -half_y_m to half_y_m, z -2 to 6 m.
map::VoxelGrid wallAtTenMetres(double half_y_m) {
  map::GridGeometry g;
  g.origin = Eigen::Vector3d(-2, -half_y_m, -2);
  g.resolution = 0.2;
  g.size = Eigen::Vector3i(70, static_cast<int>(std::lround(2 * half_y_m / 0.2)), 40);
  map::VoxelGrid grid(g, map::CellState::Free);
  for (int y = 0; y < g.size.y(); ++y)
    for (int z = 0; z < g.size.z(); ++z) grid.set({60, y, z}, map::CellState::Occupied);
  return grid;
}

TEST(RangeAssociation, MapRayWhenNoLidarPointFallsIn) {
  const map::VoxelGrid grid = wallAtTenMetres(10.0);
  const auto hit = castRay(grid, Eigen::Vector3d(0.05, 0.03, 0.01), Eigen::Vector3d(1, 0, 0), 40);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(*hit, 10.0 - 0.05, 1e-6);
  const Eigen::Vector3d diag = Eigen::Vector3d(1, 0.5, 0.2).normalized();
  const auto hit2 = castRay(grid, Eigen::Vector3d::Zero(), diag, 40);
  ASSERT_TRUE(hit2);
  EXPECT_NEAR((diag * *hit2).x(), 10.0, 1e-6);
  EXPECT_FALSE(castRay(grid, Eigen::Vector3d::Zero(), -diag, 40));
  EXPECT_FALSE(castRay(grid, Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0), 5));
  // From outside the grid, the ray enters it first.
  const auto hit3 = castRay(grid, Eigen::Vector3d(-30, 0.1, 0.1), Eigen::Vector3d(1, 0, 0), 60);
  ASSERT_TRUE(hit3);
  EXPECT_NEAR(*hit3, 40.0, 1e-6);

  WallScene s;
  msgs::PointCloud empty;
  Viewpoint view;
  view.T_map_camera = s.T_cl.inverse();
  RangeInputs in;
  in.cloud = &empty;
  in.map = &grid;
  const auto m = measureBlob(s.seg.blobs[0], s.seg, s.cam, view, in);
  EXPECT_EQ(m.source, RangeSource::Map);
  EXPECT_NEAR(m.position.x(), 10.0, 1e-6);

  // The wall's face is entered along x: a ray 60 deg off its normal meets it at cos 0.5.
  const Eigen::Vector3d grazing = Eigen::Vector3d(0.5, std::sqrt(0.75), 0).normalized();
  const auto at = castRay(grid, Eigen::Vector3d(0.05, -8.0, 0.01), grazing, 40);
  ASSERT_TRUE(at);
  EXPECT_NEAR(faceIncidenceCosine(grid, Eigen::Vector3d(0.05, -8.0, 0.01), grazing, *at), 0.5, 1e-9);
  EXPECT_NEAR(faceIncidenceCosine(grid, Eigen::Vector3d(0.05, 0.03, 0.01), Eigen::Vector3d(1, 0, 0), *hit), 1.0, 1e-9);
}

TEST(RangeAssociation, AGrazingRaySharesMoreOfItsErrorWithEveryFrame) {
  // The same wall seen face-on and 60 deg off its normal (grand seed 9 first saw the annex fire
  // 68 deg off): the shared part of the error is the range times 0.02 rad, stretched by
  // 1 + tan(60 deg) = 2.7 along the grazing ray, and the range's own deviation grows too.
  const map::VoxelGrid grid = wallAtTenMetres(20.0);
  WallScene s;
  msgs::PointCloud empty;
  RangeInputs in;
  in.cloud = &empty;
  in.map = &grid;
  auto seenAlong = [&](double yaw) {
    Viewpoint view;
    view.T_map_camera = s.T_cl.inverse();
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    view.T_map_camera.linear() = turn * view.T_map_camera.linear();
    return measureBlob(s.seg.blobs[0], s.seg, s.cam, view, in);
  };
  const auto face_on = seenAlong(0.0), oblique = seenAlong(60.0 * M_PI / 180.0);
  ASSERT_EQ(face_on.source, RangeSource::Map);
  ASSERT_EQ(oblique.source, RangeSource::Map);
  const RangeParams p;
  EXPECT_GE(face_on.shared_sigma_m, p.shared_angle_sigma_rad * face_on.range_m);  // the blob is 4 deg off the axis
  EXPECT_LT(face_on.shared_sigma_m, 1.1 * p.shared_angle_sigma_rad * face_on.range_m);
  EXPECT_GT(oblique.shared_sigma_m, 2.5 * p.shared_angle_sigma_rad * oblique.range_m);
  const Eigen::Vector3d ray = (oblique.position - oblique.camera_position).normalized();
  EXPECT_GT(ray.dot(oblique.covariance * ray), (p.map_sigma_m + p.map_sigma_per_m * oblique.range_m) * (p.map_sigma_m + p.map_sigma_per_m * oblique.range_m));
}

/// A camera at `at` looking along +x, 45 degrees down (its optical axis meets z = at.z - d at x = d).
Viewpoint lookingDown45(const Eigen::Vector3d& at) {
  Eigen::Matrix3d optical_from_body;
  optical_from_body << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  Viewpoint view;
  view.T_map_camera.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()).toRotationMatrix() * optical_from_body.transpose();
  view.T_map_camera.translation() = at;
  return view;
}

/// A small blob at the image centre (on the optical axis).
FireBlob centreBlob() {
  FireBlob blob;
  blob.centroid = {160, 120};
  blob.area = 20;
  return blob;
}

TEST(RangeAssociation, GroundFireFromTheAltitude) {
  // A nadir-ish camera 10 m up, looking 45 degrees down: the optical axis meets the ground 10 m ahead.
  Viewpoint view = lookingDown45({0, 0, 10.5});
  view.ground_z = 0.5;
  const FireBlob blob = centreBlob();
  Segmentation seg;
  const auto m = measureBlob(blob, seg, camera320(), view, {});
  EXPECT_EQ(m.source, RangeSource::Ground);
  EXPECT_NEAR(m.position.x(), 10.0, 1e-9);
  EXPECT_NEAR(m.position.z(), 0.5, 1e-9);
  EXPECT_NEAR(m.range_m, 10 * std::sqrt(2.0), 1e-9);
  // Without altitude there is no range: a far point with a large range uncertainty.
  view.ground_z.reset();
  const auto far = measureBlob(blob, seg, camera320(), view, {});
  EXPECT_EQ(far.source, RangeSource::None);
  EXPECT_GT(far.covariance.eigenvalues().real().maxCoeff(), 50.0);
}

TEST(RangeAssociation, AMapHitOnOpenGroundGoesOntoTheAltimetersPlaneButNotUnderASlab) {
  // A ground layer (cells z in [0, 0.2): its face 0.2 m up) and a 4 m slab over x 8..12: the
  // camera 10 m up looks 45 deg down. Ahead at 10 m the map's face is 0.2 m high, so the map ray
  // stops 0.28 m short along the ray; taken onto the altimeter's plane (z = 0) it is at x = 10.5.
  // The same hit under the slab (an indoor fire through a window) keeps the map's range.
  map::GridGeometry g;
  g.origin = Eigen::Vector3d(-2, -4, 0);
  g.resolution = 0.2;
  g.size = Eigen::Vector3i(80, 40, 60);
  map::VoxelGrid grid(g, map::CellState::Free);
  for (int x = 0; x < g.size.x(); ++x)
    for (int y = 0; y < g.size.y(); ++y) grid.set({x, y, 0}, map::CellState::Occupied);
  Viewpoint view = lookingDown45({0, 0, 10.5});
  view.ground_z = 0.0;
  const FireBlob blob = centreBlob();
  Segmentation seg;
  RangeInputs in;
  in.map = &grid;
  RangeParams snap;
  snap.ground_snap_m = 0.5;
  const auto open = measureBlob(blob, seg, camera320(), view, in, snap);
  EXPECT_EQ(open.source, RangeSource::Ground);
  EXPECT_NEAR(open.position.x(), 10.5, 1e-9);
  EXPECT_NEAR(open.position.z(), 0.0, 1e-9);
  RangeParams off;
  off.ground_snap_m = 0;
  const auto unsnapped = measureBlob(blob, seg, camera320(), view, in, off);
  EXPECT_EQ(unsnapped.source, RangeSource::Map);
  EXPECT_NEAR(unsnapped.position.z(), 0.2, 1e-6);
  for (int x = 50; x < 70; ++x)
    for (int y = 0; y < g.size.y(); ++y) grid.set({x, y, 20}, map::CellState::Occupied);  // the slab, z 4.0..4.2
  // Seen from under the slab's edge height (a window), the ray reaches the ground below it.
  view.T_map_camera.translation() = Eigen::Vector3d(6.0, 0, 3.5);
  const auto indoor = measureBlob(blob, seg, camera320(), view, in, snap);
  EXPECT_EQ(indoor.source, RangeSource::Map);
  EXPECT_NEAR(indoor.position.z(), 0.2, 1e-6);
}

TEST(RangeAssociation, ABlobTheBorderCutsIsMeasuredLooselyAcrossTheRay) {
  // A 120 px wide plate 3 m ahead at the image's left border: its centroid can be half of what
  // shows away from the fire's centre, and the tracker must not take the drift as motion.
  Eigen::Matrix3d optical_from_body;
  optical_from_body << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  Viewpoint view;  // 3 m up, looking 45 degrees down at the ground
  view.T_map_camera.linear() =
      Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()).toRotationMatrix() * optical_from_body.transpose();
  view.T_map_camera.translation() = Eigen::Vector3d(0, 0, 3.0);
  view.ground_z = 0.0;
  Segmentation seg;
  seg.width = 320;
  seg.height = 240;
  FireBlob blob;
  blob.centroid = {62, 120};
  blob.area = 120 * 120;
  blob.min_px = {2, 60};
  blob.max_px = {121, 179};
  const auto whole = measureBlob(blob, seg, camera320(), view, {});
  blob.min_px.x() = 0;
  const auto cut = measureBlob(blob, seg, camera320(), view, {});
  ASSERT_TRUE(seg.cutLeft(blob) && !seg.cutRight(blob) && !seg.cutTop(blob) && !seg.cutBottom(blob));
  ASSERT_EQ(cut.source, RangeSource::Ground);
  // Across the ray (the middle eigenvalue: the covariance is round across it), as an angle: the
  // whole blob's few pixels, the cut one's half its visible width.
  auto across = [](const FireMeasurement& m) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m.covariance);
    return std::sqrt(es.eigenvalues()(1)) / m.range_m;
  };
  EXPECT_LT(across(whole), 0.05);
  EXPECT_NEAR(across(cut), 0.5 * 119 / 400.0, 0.01);
}

TEST(RangeAssociation, CovarianceGrowsWithRangeAndPoseUncertainty) {
  Viewpoint view;
  view.position_covariance = Eigen::Matrix3d::Identity() * 0.01;
  const Eigen::Vector3d ray(1, 0, 0);
  const auto near = measurementCovariance(ray, 5, 0.1, 0.01, view);
  const auto far = measurementCovariance(ray, 20, 0.3, 0.01, view);
  EXPECT_GT(far(1, 1), near(1, 1));
  EXPECT_GT(far(0, 0), near(0, 0));
  EXPECT_NEAR(near(0, 0), 0.01 + 0.01, 1e-12);
  EXPECT_NEAR(near(1, 1), 0.0025 + 0.01, 1e-12);
  Viewpoint unsure = view;
  unsure.position_covariance *= 25;
  const auto worse = measurementCovariance(ray, 5, 0.1, 0.01, unsure);
  EXPECT_GT(worse.trace(), near.trace());
}

TEST(RangeAssociation, BlobOfTargetPicksTheTargetFire) {
  auto img = backgroundImage(320, 240, 30.0f, 0.0);
  const auto cam = camera320();
  // Two fires 0.8 m apart on a wall 6 m ahead, and a larger hot object (exhaust) at the edge.
  Eigen::Isometry3d T_map_cam = Eigen::Isometry3d::Identity();  // map = optical frame here
  const Eigen::Vector3d a(-0.4, 0.0, 6.0), b(0.4, 0.0, 6.0);
  paintDisc(img, cam.project(a)->x(), cam.project(a)->y(), 5, 150.0f);
  paintDisc(img, cam.project(b)->x(), cam.project(b)->y(), 5, 150.0f);
  paintDisc(img, 290, 200, 12, 300.0f);
  const auto seg = segmentAbove(img, 100.0);
  ASSERT_EQ(seg.blobs.size(), 3u);
  const auto* ba = blobOfTarget(seg, cam, T_map_cam, a + Eigen::Vector3d(0.05, 0.05, 0), 30);
  const auto* bb = blobOfTarget(seg, cam, T_map_cam, b, 30);
  ASSERT_NE(ba, nullptr);
  ASSERT_NE(bb, nullptr);
  EXPECT_NEAR(ba->centroid.x(), cam.project(a)->x(), 0.5);  // a digital disc
  EXPECT_NEAR(bb->centroid.x(), cam.project(b)->x(), 0.5);
  EXPECT_EQ(blobOfTarget(seg, cam, T_map_cam, Eigen::Vector3d(0, 0, -6), 30), nullptr);  // behind
}

}  // namespace
}  // namespace brigade::perception
