#pragma once
/// @file compass_model.hpp
/// The compass measurement of Hoshino et al., eqs. 18-19 (the outputs of eqs. 15-16 written in
/// the filter's state), and its inverse, eq. 3. With D the declination (the paper's "variance"):
///   Vx = rx Hi cos(theta - D) + mx,   Vy = ry Hi sin(theta - D) + my.
/// Every use of the compass model (the update, the magnitude gate, the start-up heading, the
/// disturbance detector's prediction) goes through these functions.

#include <Eigen/Core>

#include "nav/fusion/kalman_update.hpp"

namespace nav::fusion::models {

/// h(x) of eqs. 18-19: the reading (Vx, Vy) the state predicts.
Eigen::Vector2d compassPrediction(const NavVector& x, double declination_rad);

/// dh/dx of eqs. 18-19 at x (nonzero in theta, mx, my, rx Hi, ry Hi).
NavJacobian<2> compassJacobian(const NavVector& x, double declination_rad);

/// The linearised compass measurement of `reading` with white noise `noise_sd` per axis.
Measurement<2> compassMeasurement(const NavVector& x, const Eigen::Vector2d& reading,
                                  double declination_rad, double noise_sd);

/// eq. 3 through the state's calibration: the magnetic heading psi_m (rad) a reading implies,
/// atan2((Vy - my) / (ry Hi), (Vx - mx) / (rx Hi)).
double compassMagneticHeading(const NavVector& x, const Eigen::Vector2d& reading);

/// The reading's distance from the ellipse's centre in units of the semi-axes: 1 on the ellipse
/// of the state's calibration. A disturbed field moves it off 1.
double compassNormalisedRadius(const NavVector& x, const Eigen::Vector2d& reading);

/// The change of the reading that a rotation by `turn_rad` ending at the state's heading
/// explains (eqs. 15-16 at the two headings, differenced): the offsets cancel, so it holds
/// whatever the body magnetization.
Eigen::Vector2d compassChangeOverTurn(const NavVector& x, double declination_rad, double turn_rad);

/// The ellipse's mean semi-axis, 0.5 (|rx Hi| + |ry Hi|): the field amplitude in compass units.
double compassAmplitude(const NavVector& x);

}  // namespace nav::fusion::models
