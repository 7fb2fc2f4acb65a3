#pragma once
// From a blob in the image to a 3D fire measurement in the map, Section 5.1 of the paper: the
// range comes from the LIDAR points that project into the blob (intrinsics plus the LIDAR-camera
// extrinsic), else from the prior map (the pixel ray cast to the first occupied voxel), else, for
// ground fires, from the ground plane under the robot (its altitude). The covariance is an
// ellipsoid along the ray (range uncertainty of the source used) and across it (pixel and
// attitude uncertainty times range), plus the robot's position uncertainty.

#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "brigade/core/params.hpp"
#include "brigade/map/voxel_grid.hpp"
#include "brigade/msgs/sensors.hpp"
#include "brigade/perception/thermal_segmentation.hpp"

namespace brigade::perception {

/// A pinhole camera: intrinsics for its optical frame (z forward, x right, y down) and image size.
struct CameraModel {
  msgs::CameraIntrinsics intrinsics;
  int width = 0;
  int height = 0;

  /// The image point of a point in the optical frame; nothing behind the camera (z <= 0).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_optical) const;
  /// The ray through an image point in the optical frame, with z = 1 (not unit length).
  Eigen::Vector3d ray(const Eigen::Vector2d& pixel) const;
  bool inImage(const Eigen::Vector2d& pixel) const {
    return pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < width && pixel.y() < height;
  }
};

struct RangeParams {
  int margin_px = 2;            ///< LIDAR points this close to a blob's pixels count as on it
  int min_points = 1;           ///< fewer on the blob: no LIDAR range
  double min_range_m = 0.3;     ///< nearer returns are the robot itself
  double max_range_m = 60.0;
  double lidar_sigma_m = 0.05;          ///< range noise of a LIDAR return
  double lidar_sigma_per_m = 0.01;      ///< plus this per metre (beam footprint, blob edge)
  double map_sigma_m = 0.3;             ///< the prior map's surfaces, at its resolution and age
  double map_sigma_per_m = 0.02;
  double ground_sigma_m = 0.15;         ///< ground plane: altitude noise and uneven ground
  double no_range_sigma_m = 10.0;       ///< the paper: "a large uncertainty" when nothing gives a range
  double no_range_default_m = 10.0;     ///< distance put along the ray then
  double pixel_sigma_px = 1.0;          ///< centroid noise, added to the blob's own extent
  double max_map_ray_m = 40.0;
  /// The pose's yaw and the camera's mounting err alike in every frame from one viewpoint: this
  /// times the range, stretched by 1 + tan(incidence) along a ray that meets its surface at a
  /// grazing angle, is the part of a measurement's error that averaging frames does not shrink
  /// (grand seed 9: seven frames from 7 m, 68 deg off the wall's normal, were 0.76 m off) [rad].
  double shared_angle_sigma_rad = 0.02;
  /// A LIDAR or map hit this near the altimeter's ground, on the map's ground with open sky
  /// above it, is taken onto the altimeter's plane: the prior map's ground cell puts its face a
  /// cell high (0.6 m along a ray 20 deg down), and an oblique blob's median LIDAR range is not
  /// its centroid's (the blanket's fire was 0.33 m off). Open sky only: an indoor fire seen
  /// through a window beside the ground became an outdoor one (default seed 14) [m]; 0: off.
  /// Off by default: with the open-sky test it still made a fire report 3.4 m off of default seed
  /// 10's indoor fire, the M600 was sent to it as a facade fire and met the annex roof.
  double ground_snap_m = 0.0;
  void visit(ParamVisitor& v) {
    v.value("ground_snap_m", ground_snap_m, "hits this near the altimeter's open ground go onto its plane [m] (0: off)", {.min = 0.0, .max = 2.0});
    v.value("shared_angle_sigma_rad", shared_angle_sigma_rad, "angle error every frame from a viewpoint shares [rad]", {.min = 0.0, .max = 0.5});
    v.value("margin_px", margin_px, "LIDAR points within this many pixels of a blob count [px]", {.min = 0, .max = 50});
    v.value("min_points", min_points, "fewest LIDAR points on a blob for a LIDAR range", {.min = 1});
    v.value("min_range_m", min_range_m, "nearest LIDAR return used [m]", {.min = 0.0});
    v.value("max_range_m", max_range_m, "farthest LIDAR return used [m]", positive<double>());
    v.value("lidar_sigma_m", lidar_sigma_m, "LIDAR range standard deviation [m]", positive<double>());
    v.value("lidar_sigma_per_m", lidar_sigma_per_m, "added per metre of range [m/m]", {.min = 0.0});
    v.value("map_sigma_m", map_sigma_m, "map ray range standard deviation [m]", positive<double>());
    v.value("map_sigma_per_m", map_sigma_per_m, "added per metre of range [m/m]", {.min = 0.0});
    v.value("ground_sigma_m", ground_sigma_m, "ground plane height standard deviation [m]", positive<double>());
    v.value("no_range_sigma_m", no_range_sigma_m, "range standard deviation without any range [m]", positive<double>());
    v.value("no_range_default_m", no_range_default_m, "range assumed without any range [m]", positive<double>());
    v.value("pixel_sigma_px", pixel_sigma_px, "centroid standard deviation [px]", positive<double>());
    v.value("max_map_ray_m", max_map_ray_m, "longest ray cast into the map [m]", positive<double>());
    v.check(max_range_m > min_range_m, "max_range_m", "must be above min_range_m");
  }
};

/// The robust range along a blob's centroid ray from the LIDAR points on it: the median range of
/// the points on the blob's pixels (grown by margin_px), of the nearest cluster that holds a
/// quarter of them, so neither a return through a gap beside the fire nor a stray nearer one
/// moves it.
struct LidarRange {
  double range_m = 0;  ///< along the centroid ray, from the camera centre
  int points = 0;
  double spread_m = 0;  ///< median absolute deviation of the ranges used
};
std::optional<LidarRange> lidarRange(const FireBlob& blob, const Segmentation& seg, const CameraModel& camera,
                                     const msgs::PointCloud& cloud, const Eigen::Isometry3d& T_camera_lidar,
                                     const RangeParams& params = {});

/// Distance along a unit ray from `origin` to the first occupied voxel (exact voxel traversal,
/// Amanatides-Woo); nothing within `max_range_m` or outside the grid.
std::optional<double> castRay(const map::VoxelGrid& grid, const Eigen::Vector3d& origin,
                              const Eigen::Vector3d& unit_direction, double max_range_m);
/// `p` lies on the map's ground (an occupied cell at it or just under it) with nothing over it in
/// the map: open ground, outdoors.
bool openGround(const map::VoxelGrid& grid, const Eigen::Vector3d& p);
/// |cos| of the angle between a unit ray and the normal of the voxel face it enters at `range_m`
/// (the axis along which the cell changes there); 1 when that cannot be told.
double faceIncidenceCosine(const map::VoxelGrid& grid, const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_direction, double range_m);

enum class RangeSource { Lidar, Map, Ground, None };
const char* toString(RangeSource source);

/// Where the camera was and how sure the robot is of it.
struct Viewpoint {
  Eigen::Isometry3d T_map_camera = Eigen::Isometry3d::Identity();  ///< optical frame in the map
  Eigen::Matrix3d position_covariance = Eigen::Matrix3d::Identity() * 0.01;  ///< robot position [m^2]
  double attitude_sigma_rad = 0.02;  ///< robot and mount orientation, every axis
  /// Height of the ground below the camera, when an altimeter gives it (ground fires).
  std::optional<double> ground_z;
};

/// A fire seen once: a point in the map with its covariance.
struct FireMeasurement {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  Eigen::Vector3d camera_position = Eigen::Vector3d::Zero();  ///< where it was seen from (map)
  double range_m = 0;
  RangeSource source = RangeSource::None;
  /// The part of its error every frame from this viewpoint shares (RangeParams::
  /// shared_angle_sigma_rad); infinite without a range.
  double shared_sigma_m = std::numeric_limits<double>::infinity();
  double peak_celsius = 0;
  int area_px = 0;
  double area_m2 = 0;  ///< the blob's size on the surface (facing the camera); 0 without a range
  Eigen::Vector2d pixel{0, 0};
};

/// Everything a frame offers for ranging; any of the pointers may be null.
struct RangeInputs {
  const msgs::PointCloud* cloud = nullptr;  ///< in the LIDAR frame
  Eigen::Isometry3d T_camera_lidar = Eigen::Isometry3d::Identity();
  const map::VoxelGrid* map = nullptr;
};

/// The 3D measurement of one blob: LIDAR, else map, else ground, else a far point with a large
/// range uncertainty (so the filter triangulates it from other viewpoints).
FireMeasurement measureBlob(const FireBlob& blob, const Segmentation& seg, const CameraModel& camera,
                            const Viewpoint& view, const RangeInputs& inputs, const RangeParams& params = {});

/// Two unit vectors across the unit `ray`, making a right-handed basis with it.
Eigen::Matrix<double, 3, 2> acrossRay(const Eigen::Vector3d& ray);

/// The covariance of a point seen at `range_m` along the map-frame unit `ray`.
Eigen::Matrix3d measurementCovariance(const Eigen::Vector3d& ray, double range_m, double range_sigma_m,
                                      double angle_sigma_rad, const Viewpoint& view);

/// The blob nearest to where a map point projects in this camera (a behaviour's target fire when
/// other fires or hot objects share the image); nullptr when the point is behind the camera, or
/// no blob centroid is within `max_distance_px`.
const FireBlob* blobOfTarget(const Segmentation& seg, const CameraModel& camera,
                             const Eigen::Isometry3d& T_map_camera, const Eigen::Vector3d& target_map,
                             double max_distance_px);

/// The target fire as the image shows it: every blob whose centroid lies within `radius_m` of the
/// target (measured in the image at the target's depth) combined into one, since a fire can show
/// as several (its plate split by the water opening, its flame); without any there, the nearest
/// blob within `search_radius_m` at that depth, or within `max_distance_px`, whichever is wider.
/// Nothing when the target is behind the camera or no blob fits.
std::optional<FireBlob> fireOfTarget(const Segmentation& seg, const CameraModel& camera,
                                     const Eigen::Isometry3d& T_map_camera, const Eigen::Vector3d& target_map,
                                     double radius_m, double search_radius_m, double max_distance_px);

}  // namespace brigade::perception
