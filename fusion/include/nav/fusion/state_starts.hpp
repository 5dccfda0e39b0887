#pragma once
/// @file state_starts.hpp
/// How states start: the StateStart values (aid_decision.hpp) the aids decide and the engine
/// applies with NavFilter::start. Each reads the filter for what the start depends on (the GPS
/// error's level, the course offset's variance) and changes nothing.

#include <Eigen/Core>

#include "nav/core/local_frame.hpp"
#include "nav/fusion/aid_decision.hpp"
#include "nav/fusion/heading_alignment.hpp"

namespace nav::fusion {

class NavFilter;

/// The heading at `theta_rad` with variance `var_rad2`, uncorrelated.
StateStart headingStart(double theta_rad, double var_rad2);
/// The heading from a measurement of the course (the motion's direction, theta + delta) of
/// variance `var_rad2`: the heading is the course less the offset delta, whose estimate stays
/// 0, so its error is the course's plus delta's and correlated with delta's by -var(delta).
StateStart headingFromCourse(const NavFilter& filter, double course_rad, double var_rad2);
/// The position at (east, north), sd `sd_m` per axis, independent of the GPS error (a given
/// start); the GPS error states at their stationary variance `gps_bias_var_m2`.
StateStart positionStart(double east_m, double north_m, double sd_m, double gps_bias_var_m2);
/// The position at a GPS fix whose white noise has variance `white_var_m2`: its error is that
/// noise plus the receiver's correlated error c (variance `gps_bias_var_m2`), so P_pp = white +
/// var(c) and P_pc = -var(c) (the next fix, sharing c, constrains the motion, not the place).
StateStart positionFromFix(const EastNorth& fix, double white_var_m2, double gps_bias_var_m2);
/// Heading, gyro bias and position from the fit of the GPS motion (heading_alignment.hpp). The
/// position's error is then mostly the receiver's correlated error over the fit (the fit
/// averages it): P_pp = fit + var(c), P_pc = -var(c). The fit is of the motion's direction,
/// the course theta + delta: theta's error includes delta's (P_theta,delta = -var(delta)).
StateStart alignmentStart(const NavFilter& filter, const AlignmentSolution& sol);
/// The compass calibration (eq. 8's offsets, the ellipse's semi-axes) at `cal` with
/// covariance `cov`; the calibration states become live.
StateStart compassCalibrationStart(const Eigen::Vector4d& cal, const Eigen::Matrix4d& cov);
/// The calibration's variances set again (offsets `offset_sd`, semi-axes `amp_sd`), their
/// values kept and their correlations forgotten: a calibration to learn again.
StateStart compassCalibrationReopened(const NavFilter& filter, double offset_sd, double amp_sd);

}  // namespace nav::fusion
