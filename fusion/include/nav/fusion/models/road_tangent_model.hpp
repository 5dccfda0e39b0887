#pragma once
/// @file road_tangent_model.hpp
/// The car follows a bending road: its course is the road's tangent at the car's own place.
/// With b0 the road's bearing at `on_road` (clockwise from north), kappa its curvature (rad/m,
/// clockwise positive, the bearing's change per metre along the road) and u = (sin b0, cos b0)
/// the direction along it, the bearing at the car is b(p) = b0 + kappa u . (p - on_road), and
/// h(x) = theta + delta - b(p), measured 0. The position term is what a bend couples: a car
/// placed too far along it reads the bearing of a later piece, so on a bend the heading and
/// the along-road position are observed together, not the heading alone.

#include "nav/core/local_frame.hpp"
#include "nav/fusion/kalman_update.hpp"

namespace nav::fusion::models {

/// The road's bearing at, and curvature around, a point on it.
struct RoadTangent {
  EastNorth on_road;                 ///< the matched point
  double bearing_rad = 0.0;          ///< b0
  double curvature_rad_per_m = 0.0;  ///< kappa
};

/// h(x) = theta + delta - b(p), radians, wrapped to (-pi, pi].
double roadTangentPrediction(const NavVector& x, const RoadTangent& road);
/// dh/dx = e_theta^T + e_delta^T - kappa (sin b0, cos b0) on (east, north).
NavJacobian<1> roadTangentJacobian(const RoadTangent& road);
/// "Moving along the road's tangent, within `sd_rad`".
Measurement<1> roadTangentMeasurement(const NavVector& x, const RoadTangent& road, double sd_rad);

}  // namespace nav::fusion::models
