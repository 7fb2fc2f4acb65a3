#include "brigade/perception/thermal_segmentation.hpp"

#include <cmath>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_images.hpp"

namespace brigade::perception {
namespace {

using ::testing::HasSubstr;
using testing::backgroundImage;
using testing::paintDisc;
using testing::paintRect;

ThermalCalibration calibration320() { return ThermalCalibration{}; }

TEST(ThermalSegmentation, FindsKnownBlobsAndIgnoresHotNonFire) {
  auto img = backgroundImage(320, 240, 40.0f, 0.3);
  const int disc_area = paintDisc(img, 80.0, 60.0, 6.0, 120.0f);       // a plate
  paintRect(img, 200, 150, 209, 154, 150.0f);                           // a hotter, wider one
  img.at(204, 152) = 180.0f;                                            // its peak
  paintRect(img, 20, 180, 79, 229, 80.0f);                              // sun-heated metal: hot, not a fire
  img.at(300, 20) = 250.0f;                                             // one hot pixel (noise)
  paintRect(img, 150, 30, 150, 60, 200.0f);                             // a one-pixel sliver

  const auto seg = segmentFire(img, calibration320());
  EXPECT_DOUBLE_EQ(seg.threshold_celsius, 87.0);  // halfway between 64 and 110
  ASSERT_EQ(seg.blobs.size(), 2u);
  // Largest first: the 10 x 5 rectangle (50 px) against the disc (113 px)... the disc is larger.
  const auto& disc = seg.blobs[0];
  const auto& rect = seg.blobs[1];
  EXPECT_EQ(disc.area, disc_area);
  EXPECT_NEAR(disc.centroid.x(), 80.0, 0.05);
  EXPECT_NEAR(disc.centroid.y(), 60.0, 0.05);
  EXPECT_NEAR(disc.peak_celsius, 120.0, 1e-4);
  EXPECT_NEAR(disc.mean_celsius, 120.0, 1e-4);
  EXPECT_EQ(rect.area, 50);
  EXPECT_NEAR(rect.centroid.x(), 205.0, 1e-9);
  EXPECT_NEAR(rect.centroid.y(), 152.5, 1e-9);
  EXPECT_NEAR(rect.peak_celsius, 180.0, 1e-4);
  EXPECT_NEAR(rect.mean_celsius, (49 * 150.0 + 180.0) / 50, 1e-4);
  EXPECT_EQ(rect.min_px, Eigen::Vector2i(200, 150));
  EXPECT_EQ(rect.max_px, Eigen::Vector2i(209, 154));
  // Mask and labels agree with the blobs, and nothing else is set.
  std::size_t set = 0;
  for (auto m : seg.mask) set += m;
  EXPECT_EQ(set, static_cast<std::size_t>(disc.area + rect.area));
  EXPECT_EQ(seg.labelAt(80, 60), disc.label);
  EXPECT_EQ(seg.labelAt(205, 152), rect.label);
  EXPECT_EQ(seg.labelAt(300, 20), 0);
  EXPECT_EQ(seg.labelAt(150, 45), 0);
  EXPECT_EQ(seg.labelAt(50, 200), 0);
}

TEST(ThermalSegmentation, OpeningOffKeepsSliversAndMinAreaDropsSpecks) {
  auto img = backgroundImage(64, 48, 30.0f, 0.0);
  paintRect(img, 10, 5, 10, 30, 200.0f);  // 26 px sliver
  img.at(50, 40) = 200.0f;
  SegmentationParams p;
  p.opening_radius_px = 0;
  p.min_area_px = 2;
  ThermalCalibration cal;
  cal.width = 64;
  cal.height = 48;
  const auto seg = segmentFire(img, cal, p);
  ASSERT_EQ(seg.blobs.size(), 1u);
  EXPECT_EQ(seg.blobs[0].area, 26);
}

TEST(ThermalSegmentation, BlobsTouchingTheBorderAreKept) {
  auto img = backgroundImage(40, 30, 20.0f, 0.0);
  paintRect(img, 0, 0, 5, 4, 300.0f);
  ThermalCalibration cal;
  cal.width = 40;
  cal.height = 30;
  const auto seg = segmentFire(img, cal);
  ASSERT_EQ(seg.blobs.size(), 1u);
  EXPECT_EQ(seg.blobs[0].area, 30);
}

TEST(ThermalSegmentation, ImageSizeNotMatchingTheCalibrationIsAnError) {
  auto img = backgroundImage(640, 512, 20.0f, 0.0);
  try {
    segmentFire(img, calibration320(), {}, "front/image");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("front/image"));
    EXPECT_THAT(e.what(), HasSubstr("640 x 512"));
    EXPECT_THAT(e.what(), HasSubstr("calibrated for 320 x 240"));
  }
}

TEST(ThermalSegmentation, NanTemperatureIsAnError) {
  auto img = backgroundImage(320, 240, 20.0f, 0.0);
  img.at(17, 33) = std::nanf("");
  try {
    segmentFire(img, calibration320());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("pixel (17, 33) is NaN"));
  }
}

TEST(ThermalSegmentation, InconsistentImageIsAnError) {
  auto img = backgroundImage(32, 24, 20.0f, 0.0);
  img.celsius.pop_back();
  EXPECT_THROW(segmentAbove(img, 100.0), Error);
}

TEST(ThermalCalibration, MissingCameraIsAnError) {
  ThermalCalibrations cals;
  cals.cameras.push_back(ThermalCalibration{});
  EXPECT_EQ(&cals.of("front"), &cals.cameras[0]);
  try {
    cals.of("nadir", "m600.yaml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("m600.yaml: no thermal calibration for camera 'nadir'"));
  }
}

TEST(ThermalCalibration, LoadsAndValidatesFiles) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto good = dir / "perception_cal_good.yaml";
  std::ofstream(good) << "cameras:\n  - camera: front\n    fire_celsius: 100\n    background_celsius: 60\n"
                         "  - camera: nadir\n    width: 640\n    height: 512\n    threshold_celsius: 95\n";
  const auto cals = loadThermalCalibrations(good);
  ASSERT_EQ(cals.cameras.size(), 2u);
  EXPECT_DOUBLE_EQ(cals.of("front").threshold(), 80.0);
  EXPECT_DOUBLE_EQ(cals.of("nadir").threshold(), 95.0);
  EXPECT_EQ(cals.of("nadir").width, 640);

  const auto bad = dir / "perception_cal_bad.yaml";
  std::ofstream(bad) << "cameras:\n  - camera: front\n    fire_celsius: 50\n    background_celsius: 60\n";
  try {
    loadThermalCalibrations(bad);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("perception_cal_bad.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("fire_celsius"));
  }
  const auto twice = dir / "perception_cal_twice.yaml";
  std::ofstream(twice) << "cameras:\n  - camera: front\n  - camera: front\n";
  EXPECT_THROW(loadThermalCalibrations(twice), Error);
  EXPECT_THROW(loadThermalCalibrations(dir / "perception_cal_absent.yaml"), Error);
  std::filesystem::remove(good);
  std::filesystem::remove(bad);
  std::filesystem::remove(twice);
}

TEST(ThermalSegmentation, MergesBlobsOfOneFire) {
  // A plate whose water opening splits it into a top and a bottom strip, and another fire.
  auto img = backgroundImage(320, 240, 30.0f, 0.0);
  paintRect(img, 100, 50, 129, 57, 110.0f);   // 240 px
  paintRect(img, 100, 72, 129, 79, 120.0f);   // 240 px
  paintRect(img, 200, 60, 209, 69, 150.0f);   // 100 px
  auto seg = segmentFire(img, calibration320());
  ASSERT_EQ(seg.blobs.size(), 3u);
  std::vector<int> group(3);
  for (std::size_t k = 0; k < 3; ++k) group[k] = seg.blobs[k].area == 100 ? 1 : 0;
  mergeBlobs(seg, group);
  ASSERT_EQ(seg.blobs.size(), 2u);
  const auto& plate = seg.blobs[0];
  EXPECT_EQ(plate.label, 1);
  EXPECT_EQ(plate.area, 480);
  EXPECT_NEAR(plate.centroid.x(), 115.0, 1e-9);
  EXPECT_NEAR(plate.centroid.y(), 65.0, 1e-9);
  EXPECT_NEAR(plate.peak_celsius, 120.0, 1e-4);
  EXPECT_NEAR(plate.mean_celsius, 115.0, 1e-4);
  EXPECT_EQ(plate.min_px, Eigen::Vector2i(100, 50));
  EXPECT_EQ(plate.max_px, Eigen::Vector2i(129, 79));
  EXPECT_EQ(seg.labelAt(110, 52), 1);
  EXPECT_EQ(seg.labelAt(110, 75), 1);
  EXPECT_EQ(seg.labelAt(205, 65), 2);
  EXPECT_EQ(seg.blobs[1].label, 2);
  EXPECT_EQ(seg.blobs[1].area, 100);
  EXPECT_THROW(mergeBlobs(seg, {0}), Error);
}

TEST(ThermalSegmentation, NearestBlob) {
  auto img = backgroundImage(320, 240, 30.0f, 0.0);
  paintDisc(img, 100, 100, 4, 150.0f);
  paintDisc(img, 130, 100, 5, 150.0f);
  const auto seg = segmentFire(img, calibration320());
  ASSERT_EQ(seg.blobs.size(), 2u);
  const auto* a = nearestBlob(seg, {104, 101}, 20);
  ASSERT_NE(a, nullptr);
  EXPECT_NEAR(a->centroid.x(), 100, 0.1);
  const auto* b = nearestBlob(seg, {120, 100}, 20);
  ASSERT_NE(b, nullptr);
  EXPECT_NEAR(b->centroid.x(), 130, 0.1);
  EXPECT_EQ(nearestBlob(seg, {250, 200}, 20), nullptr);
}

}  // namespace
}  // namespace brigade::perception
