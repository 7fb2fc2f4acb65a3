#pragma once
// One robot's fire perception, the pieces wired together: per thermal camera a calibration and a
// pinhole model; per frame segmentation, range association and the tracker update; and what the
// robot's adapters (next: tasks::FireTrackSource and tasks::ThermalFireView) ask of it: the
// confirmed fires, and the blob of a given target fire in a camera's latest image. No Bus here:
// the robot module feeds frames in and reads results out.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "brigade/core/params.hpp"
#include "brigade/core/time.hpp"
#include "brigade/map/voxel_grid.hpp"
#include "brigade/perception/fire_tracker.hpp"
#include "brigade/perception/range_association.hpp"
#include "brigade/perception/thermal_segmentation.hpp"

namespace brigade::perception {

struct FirePerceptionParams {
  SegmentationParams segmentation;
  RangeParams range;
  FireTrackerParams tracker;
  double max_view_range_m = 40.0;  ///< tracks farther than this from the camera are not "in view"
  /// Blobs measured closer than this in 3D are one fire (a plate split by its water opening, a
  /// flame apart from its plate); two fires closer than this cannot be told apart.
  double merge_distance_m = 0.6;
  double target_radius_m = 0.5;   ///< blobs this close to a target fire are that fire (blobOf)
  /// With none that close, the nearest blob this close is: a goal's estimate can be 0.8 m off
  /// (grand seed 9, a facade fire first seen along its wall), and the attack's square manoeuvre
  /// passed the fire without taking it for its own.
  double target_search_m = 1.0;
  void visit(ParamVisitor& v) {
    v.group("segmentation", segmentation, "thermal segmentation");
    v.group("range", range, "range association");
    v.group("tracker", tracker, "fire tracks");
    v.value("max_view_range_m", max_view_range_m, "a track farther away is not in a camera's view [m]", positive<double>());
    v.value("merge_distance_m", merge_distance_m, "blobs measured closer than this are one fire [m]", {.min = 0.0});
    v.value("target_radius_m", target_radius_m, "blobs this close to a target fire are that fire [m]", positive<double>());
    v.value("target_search_m", target_search_m, "with none that close, the nearest blob this close is [m]", positive<double>());
  }
};

/// What one camera saw last.
struct CameraFrame {
  Time stamp;
  Segmentation segmentation;
  Viewpoint view;
  std::vector<FireMeasurement> measurements;  ///< one per blob, in blob order
};

class FirePerception {
 public:
  explicit FirePerception(FirePerceptionParams params = {}, const map::VoxelGrid* prior_map = nullptr);

  /// Throws brigade::Error when the model's image size is not the calibration's, or the camera is
  /// added twice.
  void addCamera(const std::string& name, const CameraModel& model, const ThermalCalibration& calibration);

  /// Segments the frame, measures every blob, merges blobs whose measurements lie within
  /// merge_distance_m, and updates the tracks; returns this frame. Throws
  /// brigade::Error for an unknown camera and for the segmentation's bad input (size, NaN).
  const CameraFrame& process(const std::string& camera, const msgs::ThermalImage& image, const Viewpoint& view,
                             const RangeInputs& inputs);

  /// The camera's latest frame, or nullptr before the first one.
  const CameraFrame* latest(const std::string& camera) const;
  /// In the camera's latest frame: the target fire's blobs, those within target_radius_m of where
  /// `target_map` projects, as one (else the nearest within `max_distance_px`); without a
  /// target the largest blob. Nothing when there is none.
  std::optional<FireBlob> blobOf(const std::string& camera, const std::optional<Eigen::Vector3d>& target_map,
                                 double max_distance_px = 40.0) const;
  /// Confirmed fires in "map" (kind and confidence set).
  std::vector<msgs::FireDetection> detections(const std::string& robot) const { return tracker_.detections(robot); }
  const FireTracker& tracker() const { return tracker_; }
  bool inView(const std::string& camera, const Viewpoint& view, const Eigen::Vector3d& point_map) const;

 private:
  struct Camera {
    CameraModel model;
    ThermalCalibration calibration;
    std::optional<CameraFrame> latest;
  };
  const Camera& camera(const std::string& name) const;

  FirePerceptionParams params_;
  const map::VoxelGrid* map_;
  FireTracker tracker_;
  std::map<std::string, Camera> cameras_;
};

}  // namespace brigade::perception
