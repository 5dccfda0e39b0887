#pragma once
/// @file polyline.hpp
/// Plane geometry on polylines in metres: projection of a point, point and bearing at an
/// offset. Bearings are clockwise from north (the +north axis), radians.

#include <span>

#include "nav/core/local_frame.hpp"

namespace nav::maps {

struct PolylineProjection {
  double distance_m = 0.0;
  double offset_m = 0.0;       ///< along the polyline from its first point
  double cross_track_m = 0.0;  ///< positive right of the direction of the polyline
  EastNorth point;
  double bearing_rad = 0.0;
};

/// Closest point of the polyline to `p`.
PolylineProjection projectOntoPolyline(std::span<const EastNorth> line, const EastNorth& p);
/// The point at `offset_m` along the polyline (clamped), with the bearing of its segment.
PolylineProjection pointAtOffset(std::span<const EastNorth> line, double offset_m);
/// Length of the polyline in the plane.
double polylineLength(std::span<const EastNorth> line);

}  // namespace nav::maps
