#include "brigade/core/geodesy.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "brigade/core/angles.hpp"

namespace brigade {
namespace {
constexpr double kA = 6378137.0;              // WGS-84 semi-major axis
constexpr double kF = 1.0 / 298.257223563;    // flattening
constexpr double kE2 = kF * (2.0 - kF);       // first eccentricity squared
constexpr double kDeg = kPi / 180.0;
}  // namespace

Eigen::Vector3d geodeticToEcef(const GeoPoint& p) {
  const double lat = p.latitude_deg * kDeg, lon = p.longitude_deg * kDeg;
  const double n = kA / std::sqrt(1.0 - kE2 * std::sin(lat) * std::sin(lat));
  return {(n + p.altitude_m) * std::cos(lat) * std::cos(lon), (n + p.altitude_m) * std::cos(lat) * std::sin(lon),
          (n * (1.0 - kE2) + p.altitude_m) * std::sin(lat)};
}

GeoPoint ecefToGeodetic(const Eigen::Vector3d& e) {
  const double lon = std::atan2(e.y(), e.x());
  const double rho = std::hypot(e.x(), e.y());
  double lat = std::atan2(e.z(), rho * (1.0 - kE2));
  double alt = 0.0;
  for (int i = 0; i < 8; ++i) {  // converges to below a micrometre in a few steps near the surface
    const double n = kA / std::sqrt(1.0 - kE2 * std::sin(lat) * std::sin(lat));
    alt = rho / std::cos(lat) - n;
    lat = std::atan2(e.z(), rho * (1.0 - kE2 * n / (n + alt)));
  }
  return {lat / kDeg, lon / kDeg, alt};
}

LocalTangentPlane::LocalTangentPlane(GeoPoint origin) : origin_(origin), origin_ecef_(geodeticToEcef(origin)) {
  const double lat = origin.latitude_deg * kDeg, lon = origin.longitude_deg * kDeg;
  ecef_to_enu_ << -std::sin(lon), std::cos(lon), 0.0,                                          //
      -std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat),             //
      std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat);
}

Eigen::Vector3d LocalTangentPlane::toEnu(const GeoPoint& p) const {
  return ecef_to_enu_ * (geodeticToEcef(p) - origin_ecef_);
}

GeoPoint LocalTangentPlane::toGeodetic(const Eigen::Vector3d& enu) const {
  return ecefToGeodetic(origin_ecef_ + ecef_to_enu_.transpose() * enu);
}

}  // namespace brigade
