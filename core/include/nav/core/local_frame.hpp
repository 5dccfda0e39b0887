#pragma once
/// @file local_frame.hpp
/// The one local tangent plane (east, north, up) of a drive, over GeographicLib::LocalCartesian.

#include <GeographicLib/LocalCartesian.hpp>

namespace nav {

/// A point in the local tangent plane, metres east and north of the frame's origin.
struct EastNorth {
  double east_m = 0.0;
  double north_m = 0.0;
};

/// WGS84 latitude and longitude, degrees.
struct LatLon {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};

/// Local east-north frame tangent to the WGS84 ellipsoid at an origin. Immutable after
/// construction; forward() and reverse() are const and safe to call from several threads.
/// Geodesic distance on the WGS84 ellipsoid (GeographicLib), metres.
double geodesicDistanceM(const LatLon& a, const LatLon& b);

class LocalFrame {
 public:
  /// Builds the frame at `origin` (height 0 m).
  explicit LocalFrame(const LatLon& origin);

  /// Geodetic position to local east/north metres (the point is taken at height 0).
  EastNorth forward(const LatLon& p) const;
  /// Local east/north metres to geodetic position.
  LatLon reverse(const EastNorth& p) const;

  const LatLon& origin() const { return origin_; }

 private:
  LatLon origin_;
  GeographicLib::LocalCartesian cartesian_;
  double radius_m_ = 6371000.0;  ///< Gaussian radius of curvature at the origin
};

}  // namespace nav
