#pragma once
/// @file process_model.hpp
/// The prediction of the coupled filter over one gyro step: eq. 17 of Hoshino et al. for the
/// heading with eq. 4's scale error and the bias drift of eq. 6 extended by a drift rate, the
/// dead reckoning of the position along the mid-step heading, and the decay of the GPS
/// receiver's correlated error. It gives the new mean, the transition F = I + D as a short list
/// of entries (so F P F^T costs O(n) per entry, not O(n^3)) and the process noise Q.
///
/// Real-time rules: fixed sizes, no allocation, no exceptions.

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "nav/core/settings.hpp"
#include "nav/fusion/nav_state.hpp"

namespace nav::fusion {

/// The rate gyro (process noise of the heading states). Defaults: an automotive MEMS gyro.
struct GyroConfig {
  double noise_dps = 0.05;                 ///< white rate noise per sample, 1-sigma
  double heading_walk_dps_sqrt_hz = 0.02;  ///< unmodelled heading noise (tilt, vibration)
  /// Random walk of the bias: 1e-3 deg/s/sqrt(s) is an automotive MEMS gyro's temperature
  /// drift (about 0.05 deg/s over a drive); a fibre-optic gyro would say 1e-5.
  double bias_walk_dps_sqrt_s = 1e-3;
  double initial_bias_sd_dps = 0.5;  ///< prior on the bias of a gyro never calibrated
  /// Random walk of the bias drift rate, deg/s^2/sqrt(s); 0 keeps the paper's constant bias.
  double bias_rate_walk_dps2_sqrt_s = 5e-6;
  double initial_bias_rate_sd_dps2 = 1e-4;  ///< prior on the drift rate
  /// The drift rate forgets itself with this time constant (first-order Gauss-Markov), so an
  /// outage does not extrapolate a rate learnt before it for ever; 0: a random walk (no decay).
  double bias_rate_time_constant_s = 0.0;
  /// Estimate e of eq. 4 (the 7th state): many turns one way (roundabouts, ramps) otherwise
  /// leave the heading wrong and the filter overconfident.
  bool estimate_scale = true;
  double initial_scale_sd = 0.02;
  double scale_walk_sqrt_s = 1e-5;
  double max_step_s = 0.5;  ///< a longer step between gyro samples is a gap: not integrated

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, noise_dps);
    NAV_SETTING(v, heading_walk_dps_sqrt_hz);
    NAV_SETTING(v, bias_walk_dps_sqrt_s);
    NAV_SETTING(v, initial_bias_sd_dps);
    NAV_SETTING(v, bias_rate_walk_dps2_sqrt_s);
    NAV_SETTING(v, initial_bias_rate_sd_dps2);
    NAV_SETTING(v, bias_rate_time_constant_s);
    NAV_SETTING(v, estimate_scale);
    NAV_SETTING(v, initial_scale_sd);
    NAV_SETTING(v, scale_walk_sqrt_s);
    NAV_SETTING(v, max_step_s);
  }
};

/// The odometer or speedometer (process noise of the position and of its scale).
struct OdometerConfig {
  double distance_noise_frac = 0.01;  ///< along-track error per metre driven, 1-sigma
  /// Unmodelled motion (lane changes, slip), m/sqrt(s), while moving.
  double position_walk_m_sqrt_s = 0.3;
  double initial_scale_sd = 0.03;  ///< odometer scale prior: 1 +- 3 %
  double scale_walk_sqrt_s = 1e-5;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, distance_noise_frac);
    NAV_SETTING(v, position_walk_m_sqrt_s);
    NAV_SETTING(v, initial_scale_sd);
    NAV_SETTING(v, scale_walk_sqrt_s);
  }
};

/// The car as a body that moves: where it goes against where it points.
struct VehicleConfig {
  /// sd of the course over ground minus the heading (slip, mounting): a heading known only
  /// from the motion is no better than this. The real RAV4 log's offset is 0.9 deg.
  double course_offset_sd_deg = 1.0;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, course_offset_sd_deg);
  }
};

/// The GPS receiver's error: a white part and a time-correlated part (first-order Gauss-Markov
/// per axis), both in proportion to the fix's 1-sigma (gps::fixSigma). A receiver's own
/// accuracy estimate (gps_acc_m) is optimistic where GPS is worst: the real Berlin
/// urban-canyon drive's errors are 1.6 times it, mostly correlated over minutes. A sigma from
/// HDOP times the UERE (or the default) is a total error budget: it is split, not added to.
struct GpsErrorConfig {
  double white_frac = 1.0;  ///< white sd = this x a receiver-reported sigma
  /// Fixes closer together than this are not independent (receiver filtering, multipath that
  /// changes slowly): the white variance is multiplied by this / the spacing.
  double white_correlation_s = 1.0;
  double bias_frac = 1.5;       ///< correlated part's stationary sd / a receiver-reported sigma
  double dop_white_frac = 0.6;  ///< the same two for a sigma from HDOP or the default
  double dop_bias_frac = 0.8;
  double bias_time_constant_s = 120.0;  ///< correlation time of the correlated part
  /// The correlated part's stationary level follows the fixes' sigma with this time constant.
  double bias_level_time_constant_s = 10.0;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, white_frac);
    NAV_SETTING(v, white_correlation_s);
    NAV_SETTING(v, bias_frac);
    NAV_SETTING(v, dop_white_frac);
    NAV_SETTING(v, dop_bias_frac);
    NAV_SETTING(v, bias_time_constant_s);
    NAV_SETTING(v, bias_level_time_constant_s);
  }
};

/// Slow drift of the compass calibration while driving (never at a standstill).
struct CompassDriftConfig {
  double offset_walk_frac_sqrt_s = 2e-4;  ///< body magnetization, fraction of the field
  double amp_walk_frac_sqrt_s = 2e-5;     ///< body effect: very slow

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, offset_walk_frac_sqrt_s);
    NAV_SETTING(v, amp_walk_frac_sqrt_s);
  }
};

/// What the car did over one gyro step.
struct MotionStep {
  double dt_s = 0.0;
  double yaw_rate_rad_s = 0.0;  ///< raw gyro reading (sign convention applied), rad/s
  double distance_m = 0.0;      ///< measured distance, negative in reverse
  bool still = false;           ///< a confirmed standstill: heading held, calibration frozen
  /// Plane metres per metre driven where the car is (the frame's scale, LocalFrame): the
  /// distance is stretched by it before it moves the position.
  double plane_scale = 1.0;
};

/// Which groups of states are live: a group not yet started keeps zero covariance.
struct ActiveStates {
  bool heading = false;
  bool position = false;
  bool compass = false;
  bool gyro_scale = true;
  bool bias_rate = true;
};

/// F - I of one step: a few (row, col, value) entries.
struct SparseTransition {
  static constexpr int kMaxEntries = 16;
  std::array<std::uint8_t, kMaxEntries> row{};
  std::array<std::uint8_t, kMaxEntries> col{};
  std::array<double, kMaxEntries> value{};
  int size = 0;
  void add(int r, int c, double v) {
    if (v == 0.0 || size == kMaxEntries) return;
    row[size] = static_cast<std::uint8_t>(r);
    col[size] = static_cast<std::uint8_t>(c);
    value[size] = v;
    ++size;
  }
  /// The dense F = I + D (for the smoother).
  NavMatrix dense() const;
};

/// Process noise of a step: a diagonal and the position's along-track 2x2 block.
struct ProcessNoise {
  NavVector diagonal = NavVector::Zero();
  Eigen::Matrix2d position = Eigen::Matrix2d::Zero();  ///< added to the (east, north) block
};

struct ProcessConfig {
  GyroConfig gyro;
  OdometerConfig odometer;
  VehicleConfig vehicle;
  GpsErrorConfig gps_error;
  CompassDriftConfig compass_drift;
};

struct Propagation {
  SparseTransition F;
  ProcessNoise Q;
  double turn_rad = 0.0;  ///< bias- and scale-corrected heading change over the step
};

/// Advances the mean `x` over `step` and returns F and Q. `gps_bias_var_m2` is the correlated
/// GPS error's current stationary variance.
Propagation propagate(NavVector& x, const MotionStep& step, const ActiveStates& active,
                      const ProcessConfig& cfg, double gps_bias_var_m2);

/// P <- F P F^T + Q with F = I + D, in O(n) per entry of D.
void propagateCovariance(NavMatrix& P, const Propagation& p);

/// The true yaw rate of eq. 4 inverted: Omega_i = (Omega_o - b) / (1 + e), rad/s.
double trueYawRate(const NavVector& x, double measured_rad_s);

}  // namespace nav::fusion
