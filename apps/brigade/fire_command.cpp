// brigade fire detect: the fire blobs of one radiometric image (no persistence, any image size).
#include <iostream>

#include <fmt/format.h>

#include "brigade/core/error.hpp"
#include "brigade/io/radiometric_tiff.hpp"
#include "brigade/perception/thermal_segmentation.hpp"
#include "commands.hpp"

namespace brigade::app {

/// `brigade bench fire` (fire_bench_command.cpp), under `bench`.
void addFireBenchCommand(CLI::App& app, Action& action);

void addFireCommand(CLI::App& app, Action& action) {
  addFireBenchCommand(app, action);
  auto* fire = app.add_subcommand("fire", "Fire perception on thermal images");
  fire->require_subcommand(1);
  auto* detect = fire->add_subcommand("detect", "Segment the fire blobs of one radiometric TIFF (deg C)");
  struct Options {
    std::string tiff, calibration, camera;
    double threshold = 0;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  detect->add_option("--tiff", o->tiff, "float32 radiometric TIFF in deg C")->required()->check(CLI::ExistingFile);
  auto* threshold = detect->add_option("--threshold", o->threshold,
                                       "fire threshold [deg C] (default: the calibration's, else the default "
                                       "calibration's: halfway between 64 and 110 deg C)");
  auto* calibration = detect->add_option("--calibration", o->calibration,
                                         "calibration YAML (cameras: [...]); the image must have its size")
                          ->check(CLI::ExistingFile);
  detect->add_option("--camera", o->camera, "camera in --calibration (default: its first)")->needs(calibration);
  detect->add_flag("--json", o->json, "print the result as JSON");
  detect->callback([o, threshold, &action] {
    const bool explicit_threshold = threshold->count() > 0;
    action = [o, explicit_threshold] {
      const auto image = io::readRadiometricTiff(o->tiff);
      perception::Segmentation seg;
      if (!o->calibration.empty()) {
        const auto cals = perception::loadThermalCalibrations(o->calibration);
        if (cals.cameras.empty()) throw FileError(o->calibration, "cameras: no calibration in the file");
        auto cal = o->camera.empty() ? cals.cameras.front() : cals.of(o->camera, o->calibration);
        if (explicit_threshold) cal.threshold_celsius = o->threshold;
        seg = perception::segmentFire(image, cal, {}, o->tiff);
      } else {
        const double t = explicit_threshold ? o->threshold : perception::ThermalCalibration{}.threshold();
        seg = perception::segmentAbove(image, t, {}, o->tiff);
      }
      std::size_t fire_pixels = 0;
      for (auto m : seg.mask) fire_pixels += m;
      if (o->json) {
        nlohmann::json blobs = nlohmann::json::array();
        for (const auto& b : seg.blobs) {
          blobs.push_back({{"u", b.centroid.x()},
                           {"v", b.centroid.y()},
                           {"area", b.area},
                           {"peak_c", b.peak_celsius},
                           {"mean_c", b.mean_celsius},
                           {"bbox", {b.min_px.x(), b.min_px.y(), b.max_px.x(), b.max_px.y()}}});
        }
        printJson({{"tiff", o->tiff},
                   {"width", seg.width},
                   {"height", seg.height},
                   {"threshold_c", seg.threshold_celsius},
                   {"fire_pixels", fire_pixels},
                   {"blobs", blobs}});
      } else {
        std::cout << fmt::format("{}: {} x {}, threshold {:.1f} deg C, {} blobs, {} fire pixels\n", o->tiff, seg.width,
                                 seg.height, seg.threshold_celsius, seg.blobs.size(), fire_pixels);
        if (!seg.blobs.empty()) std::cout << "      u       v    area  peak_c  mean_c\n";
        for (const auto& b : seg.blobs) {
          std::cout << fmt::format("{:7.1f} {:7.1f} {:7d} {:7.1f} {:7.1f}\n", b.centroid.x(), b.centroid.y(), b.area,
                                   b.peak_celsius, b.mean_celsius);
        }
      }
      return 0;
    };
  });
}

}  // namespace brigade::app
