#include <gtest/gtest.h>

#include "brigade/core/geodesy.hpp"

namespace brigade {
namespace {

TEST(Geodesy, EnuRoundTripsAndHasTheRightScale) {
  // Abu Dhabi National Exhibition Centre, about.
  const LocalTangentPlane ltp({24.4167, 54.4350, 5.0});
  const Eigen::Vector3d p(123.4, -56.7, 18.0);
  EXPECT_TRUE(ltp.toEnu(ltp.toGeodetic(p)).isApprox(p, 1e-9));
  // One degree of latitude is about 110.8 km at 24 deg N.
  const auto north = ltp.toEnu({25.4167, 54.4350, 5.0});
  EXPECT_NEAR(north.y(), 110800.0, 300.0);
  EXPECT_NEAR(ltp.toEnu(ltp.origin()).norm(), 0.0, 1e-6);
  // ECEF of the equator at the prime meridian is the semi-major axis.
  EXPECT_NEAR(geodeticToEcef({0, 0, 0}).x(), 6378137.0, 1e-6);
}

}  // namespace
}  // namespace brigade
