#include "brigade/map/prior_map_calibration.hpp"

#include <cmath>
#include <numbers>

#include "brigade/io/files.hpp"

namespace brigade::map {

Eigen::Vector2d PriorMapCalibration::gpsToMap(const Eigen::Vector2d& enu_xy) const {
  const double c = std::cos(gps_to_map_yaw_rad), s = std::sin(gps_to_map_yaw_rad);
  return Eigen::Vector2d(c * enu_xy.x() - s * enu_xy.y(), s * enu_xy.x() + c * enu_xy.y()) + gps_to_map_xy;
}

void PriorMapCalibration::visit(ParamVisitor& v) {
  std::vector<double> xy{gps_to_map_xy.x(), gps_to_map_xy.y()};
  v.values("gps_to_map_xy", xy, "translation of the GPS ENU frame in the map frame [m]", {}, 2);
  gps_to_map_xy = Eigen::Vector2d(xy[0], xy[1]);
  v.value("gps_to_map_yaw_rad", gps_to_map_yaw_rad, "rotation of the GPS ENU frame in the map frame [rad]",
          {.min = -std::numbers::pi, .max = std::numbers::pi});
  v.value("gps_sigma_m", gps_sigma_m, "GPS horizontal standard deviation against the map [m]", positive<double>());
  v.value("compass_offset_rad", compass_offset_rad, "map yaw minus compass yaw [rad]",
          {.min = -std::numbers::pi, .max = std::numbers::pi});
  v.value("compass_sigma_rad", compass_sigma_rad, "compass residual standard deviation [rad]", positive<double>());
  v.choice("source", source, "where these numbers come from", {"estimated", "truth"});
}

PriorMapCalibration loadPriorMapCalibration(const std::filesystem::path& file) {
  return loadParams<PriorMapCalibration>(file);
}

void savePriorMapCalibration(const std::filesystem::path& file, const PriorMapCalibration& c) {
  PriorMapCalibration copy = c;
  YamlParamWriter writer;
  copy.visit(writer);
  io::writeFileAtomically(file, "# Brigade prior-map calibration (brigade map build / map truth)\n" + writer.str());
}

}  // namespace brigade::map
