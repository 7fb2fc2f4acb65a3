#pragma once
// WGS-84 geodetic coordinates and a local East-North-Up frame around an origin (the arena's "map"
// frame is ENU, REP 105). Exact through Earth-centred coordinates, not a flat-Earth shortcut.

#include <Eigen/Core>

namespace brigade {

struct GeoPoint {
  double latitude_deg = 0;
  double longitude_deg = 0;
  double altitude_m = 0;  ///< above the WGS-84 ellipsoid
};

Eigen::Vector3d geodeticToEcef(const GeoPoint& p);
GeoPoint ecefToGeodetic(const Eigen::Vector3d& ecef);

class LocalTangentPlane {
 public:
  explicit LocalTangentPlane(GeoPoint origin);
  const GeoPoint& origin() const { return origin_; }
  Eigen::Vector3d toEnu(const GeoPoint& p) const;
  GeoPoint toGeodetic(const Eigen::Vector3d& enu) const;

 private:
  GeoPoint origin_;
  Eigen::Vector3d origin_ecef_;
  Eigen::Matrix3d ecef_to_enu_;
};

}  // namespace brigade
