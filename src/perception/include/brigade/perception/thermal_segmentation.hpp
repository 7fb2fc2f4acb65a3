#pragma once
// Thermal fire segmentation on radiometric images (deg C), Section 5.1 of the paper: a threshold
// from the camera's calibration of fire against background temperatures, a morphological opening
// (drops isolated hot pixels and one-pixel slivers), 8-connected components, and per blob its
// centroid, area, peak and mean temperature. No memory of earlier frames: persistence and "keeps
// its place in the world" are the tracker's job (fire_tracker.hpp).
//
// Pixel convention (the simulator's): pixel (i, j) covers [i, i+1) x [j, j+1) in image
// coordinates, so its centre is (i + 0.5, j + 0.5) and the optical axis passes through (cx, cy).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/params.hpp"
#include "brigade/msgs/sensors.hpp"

namespace brigade::perception {

/// One camera's calibration, done once per kind of fire as in the paper: the temperature its fire
/// pixels read and the hottest background it sees; the threshold lies between the two.
struct ThermalCalibration {
  std::string camera = "front";
  int width = 320;   ///< the image size the calibration was made for [px]
  int height = 240;
  double fire_celsius = 110.0;       ///< the paper's heated plates reach 110 deg C
  double background_celsius = 64.0;  ///< sun-heated surfaces in the arena read 56-64 deg C
  double threshold_fraction = 0.5;   ///< where between the two the threshold sits
  /// Set (above -273.15) to use this threshold instead of the interpolated one [deg C].
  double threshold_celsius = -300.0;

  double threshold() const {
    return threshold_celsius > -273.15 ? threshold_celsius
                                       : background_celsius + threshold_fraction * (fire_celsius - background_celsius);
  }
  void visit(ParamVisitor& v) {
    v.value("camera", camera, "camera name (front, nadir, pan_tilt, ...)");
    v.value("width", width, "image width the calibration is for [px]", {.min = 1, .max = 8192});
    v.value("height", height, "image height the calibration is for [px]", {.min = 1, .max = 8192});
    v.value("fire_celsius", fire_celsius, "temperature fire pixels read [deg C]", {.min = -40.0, .max = 2000.0});
    v.value("background_celsius", background_celsius, "hottest background surface [deg C]", {.min = -100.0, .max = 2000.0});
    v.value("threshold_fraction", threshold_fraction, "threshold position between background (0) and fire (1)", {.min = 0.0, .max = 1.0});
    v.value("threshold_celsius", threshold_celsius, "explicit threshold; below -273.15 means interpolate [deg C]");
    v.check(fire_celsius > background_celsius, "fire_celsius", "must be above background_celsius");
  }
};

/// The calibrations of a robot's cameras (a YAML `cameras:` list).
struct ThermalCalibrations {
  std::vector<ThermalCalibration> cameras;
  void visit(ParamVisitor& v) { v.list("cameras", cameras, "one calibration per thermal camera"); }
  /// Throws brigade::Error naming `source` and the camera when there is none for it.
  const ThermalCalibration& of(const std::string& camera, const std::string& source = "calibration") const;
};
/// Reads a calibration file; errors name the file, line and key.
ThermalCalibrations loadThermalCalibrations(const std::filesystem::path& file);

struct SegmentationParams {
  int opening_radius_px = 1;  ///< square structuring element of side 2r+1; 0 turns the opening off
  int min_area_px = 3;        ///< smaller components are dropped
  void visit(ParamVisitor& v) {
    v.value("opening_radius_px", opening_radius_px, "morphological opening radius [px]", {.min = 0, .max = 10});
    v.value("min_area_px", min_area_px, "smallest blob kept [px]", {.min = 1});
  }
};

struct FireBlob {
  int label = 0;                      ///< its value in Segmentation::labels (1-based)
  Eigen::Vector2d centroid{0, 0};     ///< mean of pixel centres (u right, v down) [px]
  int area = 0;                       ///< pixels
  double peak_celsius = 0;
  double mean_celsius = 0;
  Eigen::Vector2i min_px{0, 0};       ///< bounding box, inclusive pixel indices
  Eigen::Vector2i max_px{0, 0};
};

struct Segmentation {
  int width = 0;
  int height = 0;
  double threshold_celsius = 0;
  std::vector<std::uint8_t> mask;     ///< 1 where a pixel belongs to a kept blob
  std::vector<std::int32_t> labels;   ///< 0 background, else the blob's label
  std::vector<FireBlob> blobs;        ///< largest first; ties by position, so the order is fixed

  std::int32_t labelAt(int u, int v) const { return labels[static_cast<std::size_t>(v) * width + u]; }
  /// Whether the blob touches the left, right, top or bottom image border, or any: part of it
  /// may lie outside, its centroid pulled inwards along that axis.
  bool cutLeft(const FireBlob& b) const { return b.min_px.x() <= 0; }
  bool cutRight(const FireBlob& b) const { return b.max_px.x() >= width - 1; }
  bool cutTop(const FireBlob& b) const { return b.min_px.y() <= 0; }
  bool cutBottom(const FireBlob& b) const { return b.max_px.y() >= height - 1; }
  bool clipped(const FireBlob& b) const { return cutLeft(b) || cutRight(b) || cutTop(b) || cutBottom(b); }
};

/// Segments with the calibration's threshold. Throws brigade::Error when the image size is not
/// the calibration's, or a pixel is NaN (`source` names the image in the message).
Segmentation segmentFire(const msgs::ThermalImage& image, const ThermalCalibration& calibration,
                         const SegmentationParams& params = {}, const std::string& source = "thermal image");
/// Segments at a given threshold, any image size (the `brigade fire detect` path).
Segmentation segmentAbove(const msgs::ThermalImage& image, double threshold_celsius,
                          const SegmentationParams& params = {}, const std::string& source = "thermal image");

/// The blob whose centroid is nearest to `pixel`, within `max_distance_px`; nullptr when none is.
const FireBlob* nearestBlob(const Segmentation& seg, const Eigen::Vector2d& pixel, double max_distance_px);

/// One blob from several (of one fire: a plate split by its water opening, a flame apart from its
/// plate): areas add, centroid and mean temperature are area-weighted, the box is the union.
/// The label is the largest member's.
FireBlob combineBlobs(const std::vector<const FireBlob*>& members);
/// Merges blobs in place: `group[k]` is the group of blob k (seg.blobs order); blobs of one group
/// become one, with one label in `labels`; blobs are renumbered and ordered as segmentation does.
void mergeBlobs(Segmentation& seg, const std::vector<int>& group);

}  // namespace brigade::perception
