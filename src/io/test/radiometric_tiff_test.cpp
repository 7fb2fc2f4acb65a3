#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brigade/core/error.hpp"
#include "brigade/io/files.hpp"
#include "brigade/io/radiometric_tiff.hpp"
#include "brigade/testing/testing.hpp"

namespace brigade::io {
namespace {

using ::testing::HasSubstr;
using brigade::testing::sharedData;
using brigade::testing::TempDir;

TEST(RadiometricTiff, RoundTrips) {
  TempDir dir;
  msgs::ThermalImage img;
  img.width = 32;
  img.height = 24;
  for (int i = 0; i < 32 * 24; ++i) img.celsius.push_back(20.0f + 0.5f * static_cast<float>(i % 97));
  writeRadiometricTiff(dir / "t.tiff", img);
  const auto back = readRadiometricTiff(dir / "t.tiff");
  EXPECT_EQ(back.width, 32);
  EXPECT_EQ(back.height, 24);
  EXPECT_EQ(back.celsius, img.celsius);
}

TEST(RadiometricTiff, BadFilesAreRejected) {
  TempDir dir;
  auto err = [&](const std::string& name) {
    try {
      readRadiometricTiff(dir / name);
    } catch (const FileError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(err("missing.tiff"), HasSubstr("does it exist"));
  std::ofstream(dir / "junk.tiff") << "not a tiff at all";
  EXPECT_THAT(err("junk.tiff"), HasSubstr("cannot open as TIFF"));
  // A real TIFF cut in half: the header is there, the pixels are not.
  msgs::ThermalImage img;
  img.width = 64;
  img.height = 64;
  img.celsius.assign(64 * 64, 30.0f);
  writeRadiometricTiff(dir / "full.tiff", img);
  const std::string bytes = readFileBytes(dir / "full.tiff");
  std::ofstream(dir / "cut.tiff", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_THAT(err("cut.tiff"), ::testing::AnyOf(HasSubstr("cannot read row"), HasSubstr("cannot open as TIFF")));
}

TEST(RadiometricTiff, ReadsTheFlame3Images) {
  BRIGADE_REQUIRE_DATA("thermal/flame3/tiff/willamette_00001.tiff");
  const char* files[] = {"sycan_00006", "sycan_00008", "willamette_00001", "willamette_00002",
                         "willamette_00003", "willamette_00004", "willamette_00005"};
  for (const char* f : files) {
    const auto img = readRadiometricTiff(sharedData(std::string("thermal/flame3/tiff/") + f + ".tiff"));
    EXPECT_EQ(img.width, 640) << f;
    EXPECT_EQ(img.height, 512) << f;
    const float hottest = *std::max_element(img.celsius.begin(), img.celsius.end());
    // The data README: maximum temperatures 187-596 deg C, Willamette clipping at 500.
    EXPECT_GE(hottest, 187.0f - 1.0f) << f;
    EXPECT_LE(hottest, 596.0f + 1.0f) << f;
  }
}

}  // namespace
}  // namespace brigade::io
