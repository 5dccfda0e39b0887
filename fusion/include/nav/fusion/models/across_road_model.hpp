#pragma once
/// @file across_road_model.hpp
/// The car is on the matched road: its signed distance from the line through `on_road` with
/// bearing b (clockwise from north) is zero. h(x) = n . (p - on_road) with n = (cos b, -sin b)
/// the road's right normal; measured 0. It corrects the position across the road only.

#include "nav/core/local_frame.hpp"
#include "nav/fusion/kalman_update.hpp"

namespace nav::fusion::models {

/// h(x): the signed distance right of the road line, metres.
double acrossRoadPrediction(const NavVector& x, const EastNorth& on_road, double bearing_rad);
/// dh/dx = [cos b, -sin b] on (east, north).
NavJacobian<1> acrossRoadJacobian(double bearing_rad);
/// "On the road, within `sd_m`".
Measurement<1> acrossRoadMeasurement(const NavVector& x, const EastNorth& on_road,
                                     double bearing_rad, double sd_m);

}  // namespace nav::fusion::models
