#include "nav/core/local_frame.hpp"

namespace nav {

LocalFrame::LocalFrame(const LatLon& origin)
    : origin_(origin), cartesian_(origin.lat_deg, origin.lon_deg, 0.0) {}

EastNorth LocalFrame::forward(const LatLon& p) const {
  double x = 0.0, y = 0.0, z = 0.0;
  cartesian_.Forward(p.lat_deg, p.lon_deg, 0.0, x, y, z);
  return {x, y};
}

LatLon LocalFrame::reverse(const EastNorth& p) const {
  // The plane point lies above the ellipsoid by about d^2/2R; dropping that height moves it
  // sideways by d*h/R (3 mm at 7 km). Two fixed-point steps make reverse() invert forward().
  double lat = 0.0, lon = 0.0, h = 0.0;
  EastNorth target = p;
  for (int iter = 0; iter < 3; ++iter) {
    cartesian_.Reverse(target.east_m, target.north_m, 0.0, lat, lon, h);
    if (iter == 2) break;
    const EastNorth got = forward({lat, lon});
    target.east_m += p.east_m - got.east_m;
    target.north_m += p.north_m - got.north_m;
  }
  return {lat, lon};
}

}  // namespace nav
