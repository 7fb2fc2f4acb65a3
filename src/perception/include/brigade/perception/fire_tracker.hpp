#pragma once
// Fire tracks: one information filter per fire fusing 3D measurements from several viewpoints
// (the paper's triangulation, its ref. [triangicra15]), data association with a Mahalanobis gate,
// and temporal confirmation. A track is confirmed when
//  - it was measured in at least `confirm_frames` of its last `confirm_window` frames in view,
//    over at least `min_track_seconds` (noise and transients do not persist; the time is also
//    what gives the motion test below its power against per-frame pose noise),
//  - its measurements of the last `consistency_window_s` (at least N of them, over at least
//    `min_track_seconds` and `min_baseline_m`) agree with one fixed point: their
//    weighted residual sum against their fused position is below the 99 % chi-square quantile
//    for its 3(n-1) degrees of freedom, and a constant-velocity fit of the same measurements
//    finds no velocity (99 % chi-square with 3 dof): a hot object on a moving vehicle drifts, and
//    fails the second long before the first, even while it stays inside the association gate.
//    A window, not the whole track: a few early measurements from far off (their covariance
//    optimistic) otherwise fail both tests for good, however many good ones follow,
//  - and it was seen from viewpoints at least `min_baseline_m` apart: a sun glint moves with the
//    viewpoint (the specular point follows the camera), so it only shows once the camera moves;
//    the paper's confirmation motions (a square parallel to the wall, a sweep over the ground)
//    provide this. A robot that looks from one place (SIAR at an inspection point) sets it to 0
//    and then cannot tell a glint from a fire.
// Measurements of blobs smaller than `min_area_m2` on the surface (a hot exhaust pipe; the
// arena's fires are 0.6 m plates and discs) are not used at all.
//
// Information form: Y = P^-1, y = Y x; a measurement z with covariance R adds R^-1 to Y and
// R^-1 z to y, which is exact for a static fire and makes the fusion order-independent.

#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/params.hpp"
#include "brigade/core/time.hpp"
#include "brigade/map/voxel_grid.hpp"
#include "brigade/msgs/mission.hpp"
#include "brigade/perception/range_association.hpp"

namespace brigade::perception {

struct FireTrackerParams {
  double gate_chi2 = 16.27;        ///< chi-square, 3 dof, 99.9 % (at 99 % one fix in 100 would spawn a duplicate)
  double max_gate_m = 3.0;         ///< and never farther than this, however uncertain (ranged measurements)
  int confirm_frames = 5;          ///< N: frames with a measurement before a track is a fire
  int confirm_window = 8;          ///< out of its last this many frames in view
  double min_baseline_m = 0.5;     ///< the camera moved at least this much while seeing it
  double min_track_seconds = 1.0;  ///< from its first to its latest measurement
  double consistency_window_s = 5.0;  ///< the still-fire tests judge the measurements of this last span
  double min_area_m2 = 0.02;       ///< smaller hot spots (with a known range) are not fires
  /// Floor of a track's covariance (the pose error all frames share); and no tighter than the
  /// smallest shared error of its measurements (FireMeasurement::shared_sigma_m: trial2 seed 4
  /// confirmed a fire from 28 m, 0.85 m off, and the M600 went there first).
  double min_position_std_m = 0.05;
  int drop_after_misses = 15;      ///< tentative tracks unseen this many frames in view go
  /// A ranged blob on the bearing of a confirmed fire (chi-square, 2 dof, 99.9 %), at least this
  /// much nearer, with a way to the fire in the prior map, is that fire seen past an opening's
  /// edge, not a new fire.
  double bearing_gate_chi2 = 13.82;
  double occluder_min_gap_m = 1.0;
  double min_temperature_celsius = 0;  ///< measurements of cooler blobs are ignored
  // Kind from the position against the prior map.
  double ground_z = 0.0;             ///< the arena's ground height [m]
  double ground_fire_max_height_m = 0.6;  ///< below this above ground: an outdoor (ground) fire
  double facade_max_distance_m = 0.8;     ///< an occupied voxel this close: on a facade
  double roof_search_m = 25.0;            ///< an indoor fire has a ceiling within this above it
  void visit(ParamVisitor& v) {
    v.value("gate_chi2", gate_chi2, "association gate, chi-square with 3 dof", positive<double>());
    v.value("max_gate_m", max_gate_m, "largest association distance [m]", positive<double>());
    v.value("confirm_frames", confirm_frames, "measured frames before a track is confirmed", {.min = 1});
    v.value("confirm_window", confirm_window, "out of its last this many frames", {.min = 1});
    v.value("min_baseline_m", min_baseline_m, "viewpoints of a confirmed track span at least this [m]", {.min = 0.0});
    v.value("min_track_seconds", min_track_seconds, "a confirmed track was measured over at least this [s]", {.min = 0.0});
    v.value("consistency_window_s", consistency_window_s, "the still-fire tests use the measurements of this last span [s]", positive<double>());
    v.check(consistency_window_s >= min_track_seconds, "consistency_window_s", "must be at least min_track_seconds");
    v.value("min_area_m2", min_area_m2, "measurements of smaller blobs are ignored [m^2]", {.min = 0.0});
    v.value("min_position_std_m", min_position_std_m, "no track axis is reported tighter than this [m]", {.min = 0.0});
    v.value("bearing_gate_chi2", bearing_gate_chi2, "a nearer blob on a confirmed fire's bearing is that fire (chi-square, 2 dof)", positive<double>());
    v.value("occluder_min_gap_m", occluder_min_gap_m, "a blob on a confirmed fire's bearing is taken for it when at least this much nearer [m]", positive<double>());
    v.value("drop_after_misses", drop_after_misses, "tentative tracks missed this many frames are dropped", {.min = 1});
    v.value("min_temperature_celsius", min_temperature_celsius, "measurements of cooler blobs are ignored [deg C]");
    v.value("ground_z", ground_z, "ground height of the arena [m]");
    v.value("ground_fire_max_height_m", ground_fire_max_height_m, "outdoor fires lie below this height above ground [m]", positive<double>());
    v.value("facade_max_distance_m", facade_max_distance_m, "facade fires have a wall this close [m]", positive<double>());
    v.value("roof_search_m", roof_search_m, "indoor fires have a ceiling within this above [m]", positive<double>());
    v.check(confirm_window >= confirm_frames, "confirm_window", "must be at least confirm_frames");
    v.check(confirm_window <= 32, "confirm_window", "must be at most 32 (a 32-bit history)");
  }
};

struct FireTrack {
  std::uint32_t id = 0;
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();  ///< Y = P^-1
  Eigen::Vector3d information_vector = Eigen::Vector3d::Zero();  ///< y = Y x
  std::uint32_t observations = 0;
  struct Measured {
    Time stamp;
    Eigen::Vector3d position;
    Eigen::Matrix3d information;  ///< R^-1
    Eigen::Vector3d camera_position;
  };
  std::deque<Measured> recent_measurements;  ///< those of the last consistency_window_s, oldest first
  std::uint32_t recent = 0;      ///< bit i: measured i frames in view ago (bit 0: the latest)
  int misses = 0;                ///< consecutive frames in view without a measurement
  bool confirmed = false;
  double peak_celsius = 0;
  Eigen::Vector3d last_camera_position = Eigen::Vector3d::Zero();
  Time last_seen;
  double min_std_m = 0;          ///< covariance floor (FireTrackerParams::min_position_std_m)
  double best_shared_sigma_m = std::numeric_limits<double>::infinity();  ///< smallest shared_sigma_m measured

  Eigen::Vector3d position() const;
  /// Y^-1 with every eigenvalue at least min_std_m and best_shared_sigma_m (once a measurement
  /// had a range).
  Eigen::Matrix3d covariance() const;
  /// sum (z - x)^T R^-1 (z - x) over the recent measurements at their fused x: chi-square with
  /// 3(n - 1) degrees of freedom for a fire that stays put.
  double residualChi2() const;
  /// v^T Cov(v)^-1 v of the constant-velocity fit of the recent measurements (with a weak prior
  /// on v, so a single instant is well posed): chi-square with 3 dof for a still fire.
  double velocityChi2() const;
  /// Of the recent measurements: the farthest camera position from the first one, and the span [s].
  double recentBaseline() const;
  double recentSeconds() const;
};

class FireTracker {
 public:
  explicit FireTracker(FireTrackerParams params = {}, const map::VoxelGrid* prior_map = nullptr);

  /// One camera frame's measurements. Each track takes at most one measurement per frame (the
  /// nearest in the gate, assigned in order of distance), so two fires in one image never merge;
  /// unassociated measurements start tentative tracks. `in_view` says whether a track's fire was
  /// in this camera's field of view (only those count a miss); null: every track was.
  void update(const std::vector<FireMeasurement>& measurements, Time stamp,
              const std::function<bool(const Eigen::Vector3d&)>& in_view = {});

  const std::vector<FireTrack>& tracks() const { return tracks_; }
  /// Confirmed tracks as detections in "map", with their kind and confidence.
  std::vector<msgs::FireDetection> detections(const std::string& robot) const;
  msgs::FireKind kindAt(const Eigen::Vector3d& position, const Eigen::Vector3d& seen_from) const;
  /// In [0, 1): grows with observations, shrinks with the largest position standard deviation.
  static double confidence(const FireTrack& track);
  /// The 99 % quantile of chi-square with `dof` degrees of freedom (Wilson-Hilferty).
  static double chi2Quantile99(double dof);

 private:
  /// The prior map leaves a straight way from the camera to within half a metre of the fire
  /// (false without a map).
  bool visiblePast(const Eigen::Vector3d& camera, const Eigen::Vector3d& fire) const;

  FireTrackerParams params_;
  const map::VoxelGrid* map_;
  std::vector<FireTrack> tracks_;
  std::uint32_t next_id_ = 1;
};

}  // namespace brigade::perception
