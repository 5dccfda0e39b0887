#pragma once
/// @file gps_speed_model.hpp
/// GPS speed against the speedometer: the true speed is the odometer scale times the measured
/// speed. h(x) = s * measured_speed.

#include "nav/fusion/kalman_update.hpp"

namespace nav::fusion::models {

/// h(x) = s * measured_speed_mps.
double gpsSpeedPrediction(const NavVector& x, double measured_speed_mps);
/// dh/dx = measured_speed_mps e_s^T.
NavJacobian<1> gpsSpeedJacobian(double measured_speed_mps);
/// The GPS speed `gps_speed_mps` (1-sigma `sd_mps`) against `measured_speed_mps`.
Measurement<1> gpsSpeedMeasurement(const NavVector& x, double gps_speed_mps,
                                   double measured_speed_mps, double sd_mps);

}  // namespace nav::fusion::models
