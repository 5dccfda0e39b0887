#pragma once
/// @file compass_fit.hpp
/// A robust batch fit of the compass calibration to the readings kept while learning
/// (compass_calibration.hpp): the EKF alone, started from a default calibration far from the
/// truth, can settle into a wrong solution (eqs. 18-19 are far from linear over the offsets'
/// prior); a disturbance that slipped into the learning pulls it further. Each kept reading j
/// was taken at the magnetic heading
///   psi_j = theta - D - ((R - r_j) - b (t - t_j)) / (1 + e)
/// (R - r_j the raw gyro rotation since, t - t_j the time since), so that
///   z_j = (rx Hi cos psi_j + mx, ry Hi sin psi_j + my) + noise.
/// For a heading theta and a bias b the calibration enters linearly: a grid over theta and b
/// with a closed-form least squares for (mx, rx Hi) and (my, ry Hi) finds the global
/// minimum; Gauss-Newton refines all six; readings whose residual fails a chi-square gate are
/// dropped and the fit repeated. The covariance comes from the normal equations.
///
/// Offline-grade work (a few hundred microseconds), run only while learning.

#include <Eigen/Core>
#include <array>
#include <cstddef>

#include "nav/fusion/compass_calibration.hpp"
#include "nav/fusion/nav_filter.hpp"

namespace nav::fusion {

struct CompassFitConfig {
  double heading_step_deg = 2.0;  ///< grid spacing of the heading
  int bias_steps = 2;             ///< the bias grid: the estimate +- this many sds ...
  double outlier_chi2 = 13.8;     ///< a reading's residual (2 dof) beyond this is an outlier
  int rounds = 3;                 ///< fit, drop outliers, fit again: at most this many times
  int gauss_newton_iterations = 6;
};

using CompassFitVector = Eigen::Matrix<double, 6, 1>;  ///< theta, b, mx, my, rx Hi, ry Hi
using CompassFitMatrix = Eigen::Matrix<double, 6, 6>;

struct CompassFit {
  bool ok = false;
  CompassFitVector x = CompassFitVector::Zero();
  CompassFitMatrix covariance = CompassFitMatrix::Zero();
  std::size_t used = 0;      ///< readings in the final fit
  std::size_t outliers = 0;  ///< readings dropped
  std::array<bool, CompassCalibration::kSectors * CompassCalibration::kKeptPerSector> outlier{};
};

/// Fits the kept readings of `cal` at the filter's present (heading now, bias now).
/// `noise_sd`: one reading's noise per axis. `heading_prior`: when another reference steers
/// the heading, the fit keeps the filter's heading (within its sd) instead of finding its own.
CompassFit fitCompass(const CompassCalibration& cal, const NavFilter& filter,
                      double declination_rad, double noise_sd, bool heading_prior,
                      const CompassFitConfig& cfg = {});

}  // namespace nav::fusion
