// The real-data path: FLAME 3 radiometric TIFFs through the segmentation at a 100 deg C
// calibration, against the dataset's temperature-class labels (class 1 starts near 100 deg C,
// so labels >= 1 are "at least as hot as the calibration"). The issue asks for IoU >= 0.9 on every
// Willamette image.

#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "brigade/io/png_io.hpp"
#include "brigade/io/radiometric_tiff.hpp"
#include "brigade/perception/thermal_segmentation.hpp"

namespace brigade::perception {
namespace {

const std::filesystem::path kFlame3 = std::filesystem::path(BRIGADE_SHARED_DATA) / "thermal" / "flame3";

TEST(Flame3, MaskAt100CelsiusMatchesTheLabels) {
  if (!std::filesystem::is_directory(kFlame3 / "labels")) GTEST_SKIP() << "no " << kFlame3 << " (shared data absent)";
  int images = 0;
  for (int i = 1; i <= 5; ++i) {
    const auto name = fmt::format("willamette_{:05d}", i);
    const auto tiff = kFlame3 / "tiff" / (name + ".tiff");
    const auto label = kFlame3 / "labels" / (name + ".png");
    if (!std::filesystem::exists(tiff) || !std::filesystem::exists(label)) continue;
    const auto image = io::readRadiometricTiff(tiff);
    const auto labels = io::readGrayPng(label);
    ASSERT_EQ(labels.width, image.width) << name;
    ASSERT_EQ(labels.height, image.height) << name;
    ThermalCalibration cal;
    cal.camera = "flame3";
    cal.width = image.width;
    cal.height = image.height;
    cal.threshold_celsius = 100.0;
    const auto seg = segmentFire(image, cal, {}, tiff.string());
    std::size_t inter = 0, uni = 0;
    for (std::size_t p = 0; p < labels.pixels.size(); ++p) {
      const bool ours = seg.mask[p] != 0, theirs = labels.pixels[p] >= 1;
      inter += ours && theirs;
      uni += ours || theirs;
    }
    ASSERT_GT(uni, 0u) << name << ": neither mask has a fire pixel";
    const double iou = static_cast<double>(inter) / static_cast<double>(uni);
    std::printf("%s: IoU %.4f (%zu blobs, %zu label pixels >= 1, %zu ours)\n", name.c_str(), iou, seg.blobs.size(),
                static_cast<std::size_t>(std::count_if(labels.pixels.begin(), labels.pixels.end(), [](auto v) { return v >= 1; })),
                static_cast<std::size_t>(std::count(seg.mask.begin(), seg.mask.end(), std::uint8_t{1})));
    RecordProperty(name + "_iou", fmt::format("{:.4f}", iou));
    EXPECT_GE(iou, 0.9) << name;
    ++images;
  }
  EXPECT_EQ(images, 5) << "expected the five Willamette images in " << kFlame3;
}

TEST(Flame3, PngReaderRejectsOtherFiles) {
  const auto tmp = std::filesystem::temp_directory_path() / "perception_not_a.png";
  { std::FILE* f = std::fopen(tmp.c_str(), "wb"); std::fputs("not a png at all", f); std::fclose(f); }
  EXPECT_THROW(io::readGrayPng(tmp), Error);
  EXPECT_THROW(io::readGrayPng(tmp.string() + ".absent"), Error);
  io::GrayImage img{3, 2, {0, 1, 2, 3, 4, 255}};
  io::writeGrayPng(tmp, img);
  const auto back = io::readGrayPng(tmp);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.pixels, img.pixels);
  std::filesystem::remove(tmp);
}

}  // namespace
}  // namespace brigade::perception
