#pragma once
/// @file gps_position_model.hpp
/// A GPS fix: the true position plus the receiver's time-correlated error c (a first-order
/// Gauss-Markov process per axis, states kGpsBiasEast/North) plus white noise:
///   z = [east + c_east, north + c_north] + v,  v ~ N(0, sd^2 I).
/// Modelling c is what keeps the position honest under city GPS, which is wrong by tens of
/// metres for minutes at a time: a fix is then evidence of the motion more than of the place.

#include "nav/core/local_frame.hpp"
#include "nav/fusion/kalman_update.hpp"

namespace nav::fusion::models {

/// h(x) = p + c.
Eigen::Vector2d gpsPositionPrediction(const NavVector& x);
/// dh/dx: identity on (east, north) and on (c_east, c_north).
NavJacobian<2> gpsPositionJacobian();
/// The fix `fix` (local frame) with white noise `white_sd_m` per axis.
Measurement<2> gpsPositionMeasurement(const NavVector& x, const EastNorth& fix, double white_sd_m);

}  // namespace nav::fusion::models
