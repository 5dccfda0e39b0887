#include "nav/core/local_frame.hpp"

#include <gtest/gtest.h>
#include <GeographicLib/Geodesic.hpp>

#include <cmath>

namespace nav {

TEST(LocalFrame, GivenPointsWithin5kmWhenRoundTrippedThenWithin20Micrometres) {
  const LocalFrame frame({37.7210, -122.4723});
  for (double e = -5000.0; e <= 5000.0; e += 1250.0) {
    for (double n = -5000.0; n <= 5000.0; n += 1250.0) {
      const EastNorth back = frame.forward(frame.reverse({e, n}));
      EXPECT_NEAR(back.east_m, e, 2e-5);
      EXPECT_NEAR(back.north_m, n, 2e-5);
    }
  }
}

TEST(LocalFrame, GivenAPoint50kmAwayWhenRoundTrippedThenWithinAMillimetre) {
  const LocalFrame frame({60.0, 10.0});
  const EastNorth back = frame.forward(frame.reverse({35000.0, -35000.0}));
  EXPECT_NEAR(back.east_m, 35000.0, 1e-3);
  EXPECT_NEAR(back.north_m, -35000.0, 1e-3);
}

TEST(LocalFrame, GivenAPointWhenProjectedThenDistanceAndAzimuthAgreeWithGeodesic) {
  const LatLon origin{43.7384, 7.4246};  // Monaco
  const LocalFrame frame(origin);
  const auto& geod = GeographicLib::Geodesic::WGS84();
  double lat2 = 0.0, lon2 = 0.0;
  geod.Direct(origin.lat_deg, origin.lon_deg, 30.0, 800.0, lat2, lon2);  // 800 m at 30 deg
  const EastNorth p = frame.forward({lat2, lon2});
  EXPECT_NEAR(std::hypot(p.east_m, p.north_m), 800.0, 0.01);
  EXPECT_NEAR(std::atan2(p.east_m, p.north_m) * 180.0 / M_PI, 30.0, 0.01);
  EXPECT_DOUBLE_EQ(frame.origin().lat_deg, origin.lat_deg);
}

}  // namespace nav
