#pragma once
// What the mapping flight learns besides the map (paper, Section 3.1): where the GPS frame sits in
// the map frame and how far the compass is off. `brigade map build` estimates both from the flight;
// `brigade map truth` writes the simulator's known answers in the same layout. Robots read this
// file from the prior-map folder (DIR/calibration.yaml), never the simulator's scenario.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "brigade/core/params.hpp"

namespace brigade::map {

struct PriorMapCalibration {
  /// 2D transform from the GPS's local ENU frame (the team file's datum) into the map frame:
  /// map_xy = R(gps_to_map_yaw) * enu_xy + gps_to_map_xy. Altitude is not used (the paper's GPS
  /// weight ignores it).
  Eigen::Vector2d gps_to_map_xy = Eigen::Vector2d::Zero();
  double gps_to_map_yaw_rad = 0.0;
  /// Residual of the GPS fixes against the mapped trajectory (fault-free part) [m]: the GPS sigma.
  double gps_sigma_m = 1.0;
  /// Map yaw = compass yaw + compass_offset_rad (the magnetometer's bias plus its mean distortion
  /// along the flight; what is left is spatial distortion no constant removes).
  double compass_offset_rad = 0.0;
  /// Standard deviation of the compass residual along the flight [rad].
  double compass_sigma_rad = 0.05;
  /// "estimated" (from a mapping flight) or "truth" (the simulator's known answers).
  std::string source = "estimated";

  Eigen::Vector2d gpsToMap(const Eigen::Vector2d& enu_xy) const;

  void visit(ParamVisitor& v);
};

/// The GPS frame in the map frame from pairs in time order (a fix in the datum's ENU, the
/// robot's mapped position at the fix's time), robust to the faults the paper met (minutes of
/// drift, a 15 m jump): fixes are judged by their residual averaged over their neighbours in time
/// (noise averages out, a fault does not), from a consensus start, then refitted on those within
/// max(floor, median + 3 x 1.4826 MAD) until the set settles.
struct GpsFrameFit {
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();
  double yaw = 0;
  double rms_m = 0;  ///< over the inliers
  std::size_t inliers = 0, outliers = 0;
  double span_m = 0;  ///< extent of the inliers' mapped positions: what the yaw rests on
};
GpsFrameFit fitGpsFrame(const std::vector<Eigen::Vector2d>& enu, const std::vector<Eigen::Vector2d>& mapped,
                        double floor_m = 0.5);

/// Reads DIR/calibration.yaml (or any file); throws ParamError naming the file and key.
PriorMapCalibration loadPriorMapCalibration(const std::filesystem::path& file);
/// Writes all-or-nothing, with each field's doc as a comment.
void savePriorMapCalibration(const std::filesystem::path& file, const PriorMapCalibration& c);

}  // namespace brigade::map
