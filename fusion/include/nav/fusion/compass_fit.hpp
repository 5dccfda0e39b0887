#pragma once
/// @file compass_fit.hpp
/// A robust batch fit of the heading, the gyro's bias, drift and scale and the compass
/// calibration to the readings kept while the calibration is learned or watched
/// (compass_learner.hpp). The EKF alone, started from a default calibration far from the truth,
/// linearises eqs. 18-19 where they are far from linear and can settle into a wrong solution;
/// this fit uses every kept reading at once, so each new one can revise what the earlier ones
/// decided.
///
/// Reading j was taken at the magnetic heading
///   psi_j = theta - D - (S_j - b T_j + db T_j^2 / 2) / (1 + e)
/// (S_j the raw gyro rotation since it, T_j the time since; eq. 7 with eq. 4's scale summed
/// over the steps, the bias b(t) = b - db (now - t) of eq. 6 with its drift rate), so that
///   z_j = (rx Hi cos psi_j + mx, ry Hi sin psi_j + my) + s_j + noise    (eqs. 15-16),
/// s_j the sum of the body-magnetization steps (the paper's magnet, Fig. 2) that came after
/// reading j: each step the disturbance detector saw is a free offset of the readings before
/// it, so the fit, not the detector, decides how large it was (and whether it was one at all).
///
/// Parameters (CompassFitIndex): theta (the heading now), b, the four calibration values and e
/// (in the order of their NavIndex, kTheta ... kGyroScale), db, and two steps; e is
/// considered, not estimated (CompassFitPriors). Every parameter
/// but theta has a Gaussian prior (the compass's default calibration, the gyro's priors), theta
/// one only when another reference steers the heading or a relearn starts from the gyro's
/// heading; so the fit is well posed from the first reading, and its covariance says honestly
/// how little one heading tells. Readings close in time may share a disturbance: the covariance
/// is that of the fit without the block of readings it leans on most, so that no single turn
/// decides.
///
/// The global minimum is found on a grid over theta and b, where the calibration enters
/// linearly (a closed form); Gauss-Newton with Cauchy weights (iteratively reweighted) refines
/// all parameters, so disturbance bursts lose their pull; readings whose residual then fails a
/// chi-square gate are outliers, and the covariance comes from the normal equations of the
/// rest, scaled up when the residuals are larger than the noise says.
///
/// Offline-grade work (tens of microseconds per Gauss-Newton pass over a few hundred readings),
/// run once a second while learning and every few seconds while watching.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include "nav/core/settings.hpp"

namespace nav::fusion {

struct CompassFitConfig {
  double heading_step_deg = 2.0;  ///< grid spacing of the heading
  int bias_steps = 2;             ///< the bias grid: the prior +- this many sds ...
  double outlier_chi2 = 13.8;     ///< a reading's residual (2 dof) beyond this is an outlier
  int rounds = 3;                 ///< robust passes (reweighted Gauss-Newton), at most
  int gauss_newton_iterations = 6;
  double cauchy_chi2 = 9.0;  ///< the Cauchy weights' scale: 1 / (1 + chi2 / this)
  /// Readings this close in time may share a disturbance (traffic, a bridge, the car's own
  /// electrics): no such block alone may decide the fit. The covariance is the fit's without
  /// the block whose loss widens the heading most (one turn through a burst is no calibration
  /// until a second turn agrees).
  double block_s = 10.0;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, heading_step_deg);
    NAV_SETTING(v, bias_steps);
    NAV_SETTING(v, outlier_chi2);
    NAV_SETTING(v, rounds);
    NAV_SETTING(v, gauss_newton_iterations);
    NAV_SETTING(v, cauchy_chi2);
    NAV_SETTING(v, block_s);
  }
};

/// The fit's parameters. The first seven are the NavIndex of the same state.
enum CompassFitIndex : int {
  kFitTheta = 0,
  kFitBias = 1,
  kFitOffX = 2,
  kFitOffY = 3,
  kFitAmpX = 4,
  kFitAmpY = 5,
  kFitScale = 6,
  kFitBiasRate = 7,
  kFitStep0 = 8,  ///< x, y of the first step; the second at kFitStep0 + 2
  kCompassFitSize = 12
};
inline constexpr int kCompassFitMaxSteps = 2;

using CompassFitVector = Eigen::Matrix<double, kCompassFitSize, 1>;
using CompassFitMatrix = Eigen::Matrix<double, kCompassFitSize, kCompassFitSize>;

/// One kept reading as the fit sees it.
struct CompassFitSample {
  Eigen::Vector2d z = Eigen::Vector2d::Zero();
  double raw_since_rad = 0.0;     ///< raw gyro rotation from the reading to now
  double time_since_s = 0.0;      ///< time from the reading to now
  std::uint8_t before_steps = 0;  ///< bit k: the reading came before step k
};

/// What the fit knows before the readings: a mean and a variance for every parameter but
/// theta (a tiny variance holds one), and optionally a heading. The gyro's scale is a consider
/// parameter: held at its mean (the filter's, which learns it over the whole drive), its
/// variance carried into the covariance. Left free, a burst through the only turn is explained
/// by a gyro 20 % off.
struct CompassFitPriors {
  CompassFitVector mean = CompassFitVector::Zero();
  CompassFitVector var = CompassFitVector::Ones();
  /// A heading known at some instant: theta now less the gyro's rotation since then.
  bool heading = false;
  double heading_rad = 0.0, heading_var = 1.0;
  double heading_raw_since_rad = 0.0, heading_time_since_s = 0.0;
};

inline constexpr std::size_t kCompassFitCapacity = 384;

struct CompassFitProblem {
  std::array<CompassFitSample, kCompassFitCapacity> samples{};  ///< oldest first
  std::size_t count = 0;
  double declination_rad = 0.0;
  double noise_sd = 1.0;  ///< one reading's noise per axis
  CompassFitPriors priors;
};

struct CompassFit {
  bool ok = false;
  CompassFitVector x = CompassFitVector::Zero();
  CompassFitMatrix covariance = CompassFitMatrix::Zero();
  double cost = 0.0;         ///< robust cost at x (for choosing between starts)
  std::size_t used = 0;      ///< readings within the gate
  std::size_t outliers = 0;  ///< readings beyond it
  /// The magnetic heading each reading was taken at (for the heading coverage), and whether
  /// it is an outlier, by sample index.
  std::array<float, kCompassFitCapacity> psi_rad{};
  std::array<bool, kCompassFitCapacity> outlier{};
};

/// The robust cost (trimmed squares of the readings plus the priors) of the problem at `x`: with
/// the fit's own cost, a likelihood ratio that says whether the readings refuse `x`.
double compassFitCost(const CompassFitProblem& p, const CompassFitConfig& cfg,
                      const CompassFitVector& x);

/// The priors' part of that cost.
double compassPriorCost(const CompassFitPriors& priors, const CompassFitVector& x);

/// The fit from `warm_start` (the last fit, carried to now) and, with `grid` or without a warm
/// start, from the grid's global minimum too; the one of lower robust cost.
CompassFit fitCompass(const CompassFitProblem& p, const CompassFitConfig& cfg,
                      const CompassFitVector* warm_start = nullptr, bool grid = true);

}  // namespace nav::fusion
