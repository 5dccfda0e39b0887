#include "nav/core/local_frame.hpp"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Geodesic.hpp>

#include <cmath>

namespace nav {

LocalFrame::LocalFrame(const LatLon& origin)
    : origin_(origin),
      projection_(GeographicLib::Constants::WGS84_a(), GeographicLib::Constants::WGS84_f(), 1.0) {
  double x = 0.0;
  projection_.Forward(origin.lon_deg, origin.lat_deg, origin.lon_deg, x, origin_northing_m_);
}

EastNorth LocalFrame::forward(const LatLon& p) const {
  double x = 0.0, y = 0.0;
  projection_.Forward(origin_.lon_deg, p.lat_deg, p.lon_deg, x, y);
  return {x, y - origin_northing_m_};
}

LatLon LocalFrame::reverse(const EastNorth& p) const {
  double lat = 0.0, lon = 0.0;
  projection_.Reverse(origin_.lon_deg, p.east_m, p.north_m + origin_northing_m_, lat, lon);
  return {lat, lon};
}

GridDistortion LocalFrame::distortionAt(const EastNorth& p) const {
  double lat = 0.0, lon = 0.0, gamma_deg = 0.0, k = 1.0;
  projection_.Reverse(origin_.lon_deg, p.east_m, p.north_m + origin_northing_m_, lat, lon,
                      gamma_deg, k);
  return {gamma_deg * GeographicLib::Math::degree(), k};
}

double geodesicDistanceM(const LatLon& a, const LatLon& b) {
  double s12 = 0.0;
  GeographicLib::Geodesic::WGS84().Inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg, s12);
  return s12;
}

double geodesicBearingRad(const LatLon& a, const LatLon& b) {
  double azi1 = 0.0, azi2 = 0.0;
  GeographicLib::Geodesic::WGS84().Inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg, azi1, azi2);
  return azi1 * GeographicLib::Math::degree();
}

}  // namespace nav
