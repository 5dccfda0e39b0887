#include "nav/core/local_frame.hpp"

#include <GeographicLib/Geodesic.hpp>

#include <cmath>

namespace nav {

LocalFrame::LocalFrame(const LatLon& origin)
    : origin_(origin), cartesian_(origin.lat_deg, origin.lon_deg, 0.0) {
  // Gaussian radius of curvature sqrt(M N) at the origin.
  const auto& wgs = GeographicLib::Geodesic::WGS84();
  const double e2 = wgs.EquatorialRadius() > 0 ? wgs.Flattening() * (2.0 - wgs.Flattening()) : 0.0;
  const double sphi = std::sin(origin.lat_deg * GeographicLib::Math::degree());
  const double w = 1.0 - e2 * sphi * sphi;
  radius_m_ = wgs.EquatorialRadius() * std::sqrt(1.0 - e2) / w;
}

EastNorth LocalFrame::forward(const LatLon& p) const {
  double x = 0.0, y = 0.0, z = 0.0;
  cartesian_.Forward(p.lat_deg, p.lon_deg, 0.0, x, y, z);
  return {x, y};
}

LatLon LocalFrame::reverse(const EastNorth& p) const {
  // The plane lies above the ellipsoid by about d^2 / 2R; reversing the plane point itself
  // would drop that height along a tilted normal and shift the result sideways by d h / R
  // (3 mm at 7 km, metres at 50 km). Reversing the point at the ellipsoid's height instead
  // makes reverse() invert forward() to a few micrometres.
  const double d2 = p.east_m * p.east_m + p.north_m * p.north_m;
  double lat = 0.0, lon = 0.0, h = 0.0;
  cartesian_.Reverse(p.east_m, p.north_m, -d2 / (2.0 * radius_m_), lat, lon, h);
  return {lat, lon};
}

double geodesicDistanceM(const LatLon& a, const LatLon& b) {
  double s12 = 0.0;
  GeographicLib::Geodesic::WGS84().Inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg, s12);
  return s12;
}

}  // namespace nav
