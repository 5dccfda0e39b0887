#pragma once
/// @file heading_model.hpp
/// Direct measurements of the heading. Of theta itself, h(x) = theta (a heading the car is
/// given); of the course, the direction it moves, h(x) = theta + delta (the GPS course over
/// ground, plus 180 deg in reverse; a matched road's bearing), delta being the course offset
/// (a consider state, nav_state.hpp). Innovations are wrapped to (-pi, pi].

#include "nav/fusion/kalman_update.hpp"

namespace nav::fusion::models {

/// h(x) = theta.
double headingPrediction(const NavVector& x);
/// dh/dx = e_theta^T.
NavJacobian<1> headingJacobian();
/// A heading of `heading_rad` with 1-sigma `sd_rad`.
Measurement<1> headingMeasurement(const NavVector& x, double heading_rad, double sd_rad);

/// h(x) = theta + delta.
double coursePrediction(const NavVector& x);
/// dh/dx = e_theta^T + e_delta^T.
NavJacobian<1> courseJacobian();
/// A course of `course_rad` with 1-sigma `sd_rad`.
Measurement<1> courseMeasurement(const NavVector& x, double course_rad, double sd_rad);

}  // namespace nav::fusion::models
