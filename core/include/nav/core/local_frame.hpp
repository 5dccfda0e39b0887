#pragma once
/// @file local_frame.hpp
/// The plane a drive's positions are kept in: a transverse Mercator projection of the WGS84
/// ellipsoid (GeographicLib::TransverseMercator, Krueger's series) whose central meridian
/// passes through the frame's origin, shifted so that the origin is (0, 0). It is conformal:
/// at every point the plane is the ellipsoid turned by the meridian convergence and scaled by
/// one isotropic factor, both known exactly (distortionAt()). Whatever its width (a city or a
/// country), bearings and distances on it become true ones by that rotation and scale.

#include <GeographicLib/TransverseMercator.hpp>

namespace nav {

/// A point in the plane, metres east and north of the frame's origin (grid axes).
struct EastNorth {
  double east_m = 0.0;
  double north_m = 0.0;
};

/// WGS84 latitude and longitude, degrees.
struct LatLon {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};

/// How the plane departs from the ellipsoid at one point.
struct GridDistortion {
  /// Meridian convergence: the bearing of grid north clockwise from true north, radians.
  /// A true bearing is the grid bearing plus this (zero on the origin's meridian).
  double convergence_rad = 0.0;
  /// Plane metres per metre on the ellipsoid, in every direction (1 on the origin's meridian,
  /// 1 + x^2 / 2R^2 away from it: 1.003 at 500 km).
  double scale = 1.0;
};

/// Geodesic distance on the WGS84 ellipsoid (GeographicLib), metres.
double geodesicDistanceM(const LatLon& a, const LatLon& b);
/// Geodesic azimuth at `a` of the line from `a` to `b`, radians clockwise from true north.
double geodesicBearingRad(const LatLon& a, const LatLon& b);

/// The plane of a drive or a map. Immutable after construction; forward(), reverse() and
/// distortionAt() are const and safe to call from several threads.
class LocalFrame {
 public:
  /// Builds the frame at `origin`.
  explicit LocalFrame(const LatLon& origin);

  /// Geodetic position to plane east/north metres.
  EastNorth forward(const LatLon& p) const;
  /// Plane east/north metres to geodetic position.
  LatLon reverse(const EastNorth& p) const;
  /// The convergence and scale at a plane point.
  GridDistortion distortionAt(const EastNorth& p) const;

  const LatLon& origin() const { return origin_; }

 private:
  LatLon origin_;
  GeographicLib::TransverseMercator projection_;
  double origin_northing_m_ = 0.0;  ///< the projection's northing of the origin
};

}  // namespace nav
