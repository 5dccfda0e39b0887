#pragma once
/// @file zero_rate_model.hpp
/// At a standstill the gyro reads its bias (eq. 4 with Omega_i = 0: Omega_o = b). The
/// measurement is the mean of the yaw-rate samples over a still window, with the noise of that
/// mean: h(x) = b.

#include "nav/fusion/kalman_update.hpp"

namespace nav::fusion::models {

/// h(x) = b.
double zeroRatePrediction(const NavVector& x);
/// dh/dx = e_b^T.
NavJacobian<1> zeroRateJacobian();
/// The mean rate `mean_rate_rad_s` of a still window, 1-sigma `sd_rad_s` (of the mean).
Measurement<1> zeroRateMeasurement(const NavVector& x, double mean_rate_rad_s, double sd_rad_s);

}  // namespace nav::fusion::models
