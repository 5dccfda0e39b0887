#pragma once
/// @file heading_filter.hpp
/// The extended Kalman filter of Hoshino et al., "A Kalman Filter to Estimate Direction for
/// Automotive Navigation": heading, gyro bias, body magnetization and body effect from a rate
/// gyro and a two-axis compass, with the production additions a car needs: magnetic
/// disturbance gating, observability-aware calibration, zero-rate updates at standstill and the
/// GPS course as a heading measurement.
///
/// Real-time rules: no member function allocates or throws; each costs O(1).
/// Not thread-safe: one thread owns a filter.

#include <array>
#include <cstddef>
#include <cstdint>

#include "nav/fusion/compass_disturbance.hpp"
#include "nav/fusion/heading_state.hpp"

namespace nav::fusion {

/// Tuning of the heading filter. Compass quantities are fractions of the field amplitude (the
/// ellipse's mean semi-axis), so the filter works in any compass unit.
struct HeadingFilterConfig {
  double gyro_noise_dps = 0.05;             ///< white rate noise per sample, 1-sigma
  double heading_walk_dps_sqrt_hz = 0.02;   ///< unmodelled heading noise (tilt, vibration)
  double gyro_bias_walk_dps_sqrt_s = 2e-4;  ///< random walk of the bias (temperature)
  double initial_gyro_bias_sd_dps = 0.5;
  /// Random walk of the bias drift rate, deg/s^2/sqrt(s); 0 keeps the paper's constant bias.
  double gyro_bias_rate_walk_dps2_sqrt_s = 5e-6;
  double initial_gyro_bias_rate_sd_dps2 = 1e-4;  ///< prior on the drift rate
  bool estimate_gyro_scale = false;              ///< the optional 7th state
  double initial_gyro_scale_sd = 0.02;
  double gyro_scale_walk_sqrt_s = 1e-5;

  double compass_noise_frac = 0.02;           ///< reading noise, 1-sigma, fraction of the amplitude
  double mag_offset_walk_frac_sqrt_s = 2e-4;  ///< slow drift of body magnetization
  double mag_amp_walk_frac_sqrt_s = 2e-5;     ///< body effect: very slow
  double initial_mag_offset_sd_frac = 0.5;    ///< default calibration: no offset, +-50 %
  double initial_mag_amp_sd_frac = 0.3;       ///< default calibration: circle of the first reading
  double initial_compass_heading_sd_deg = 25.0;

  double compass_gate_chi2 = 13.8;    ///< 2 dof, 99.9 %
  double magnitude_gate_frac = 0.15;  ///< |normalised radius - 1| above this: disturbed
  /// Before calibration, a reading is fused only after the car has turned this far since the
  /// last fused one: readings at one heading carry no calibration information, and fusing
  /// them makes the EKF overconfident (relinearisation with a large covariance).
  double uncalibrated_min_turn_deg = 3.0;
  /// Before calibration the reading noise is taken this many times larger, so that each
  /// update moves the state a little and the linearisation stays valid while P is large.
  double uncalibrated_noise_factor = 5;
  CompassDisturbanceConfig disturbance;  ///< jump detector; see compass_disturbance.hpp
  /// A second magnetization change sooner than this after one: recalibrate instead.
  double relearn_min_interval_s = 120.0;
  /// Readings all rejected by the gates for this long: the calibration is lost; learn it again.
  double recalibrate_after_s = 60.0;
  int calibration_sectors = 7;  ///< of 12 heading sectors of 30 deg seen while calibrating
  double calibrated_offset_sd_frac = 0.05;  ///< offsets known to this fraction: calibrated

  double zero_rate_sd_dps = 0.05;  ///< gyro reading at standstill measures the bias
  double gps_course_min_speed_mps = 5.0;
  double gps_speed_sd_mps = 0.3;  ///< course sd = atan(speed sd / speed)
  double gps_course_min_sd_deg = 1.0;
  double gps_course_gate_chi2 = 10.8;  ///< 1 dof, 99.9 %
  /// This many GPS courses in a row rejected: the heading (and the compass calibration that
  /// steered it) went wrong. The heading restarts from the course.
  int course_rejections_to_reset = 5;
  double max_gyro_dt_s = 0.5;    ///< longer steps are gaps: not integrated
  double declination_deg = 0.0;  ///< true = magnetic + declination (the paper's variance)
};

/// Result of offering a measurement to the filter.
enum class MeasurementStatus : std::uint8_t {
  kFused,                ///< used to correct the state
  kCalibrationOnly,      ///< compass: used for calibration states only (heading from elsewhere)
  kInitialized,          ///< started (or restarted) the heading from this measurement
  kRejectedGate,         ///< innovation outside the Mahalanobis gate
  kRejectedMagnitude,    ///< compass field magnitude off the estimated ellipse
  kRejectedDisturbance,  ///< compass inside a detected magnetic disturbance
  kHeldUnobservable,     ///< compass before calibration, the car has not turned since the last one
  kRejectedInvalid,      ///< NaN, out of range, or not applicable (too slow for a course)
  kNotInitialized,       ///< no heading yet: ignored
};

/// Counts the filter keeps for the summary.
struct HeadingCounters {
  std::size_t predictions = 0;
  std::size_t gyro_gaps = 0;
  std::size_t zero_rate_updates = 0;
  std::size_t compass_fused = 0;
  std::size_t compass_calibration_only = 0;
  std::size_t compass_rejected_gate = 0;
  std::size_t compass_rejected_magnitude = 0;
  std::size_t compass_rejected_disturbance = 0;
  std::size_t compass_held_unobservable = 0;
  std::size_t compass_relearned = 0;       ///< body magnetization changes detected and adopted
  std::size_t compass_recalibrations = 0;  ///< calibration lost and learned again
  std::size_t course_fused = 0;
  std::size_t course_rejected = 0;
  std::size_t heading_resets = 0;  ///< initial compass heading replaced by the GPS course
  double calibrated_at_s = -1.0;   ///< time the compass first became calibrated, -1 never
};

/// The heading EKF. Angles in radians inside; `_deg` accessors for output.
class HeadingFilter {
 public:
  explicit HeadingFilter(const HeadingFilterConfig& cfg = {});

  /// Prediction, eq. 17, over `dt_s` with the raw gyro rate. `stationary`: the car is known
  /// to stand still (speed 0): heading is held and the rate is a zero-rate measurement of the
  /// bias. Calibration states get no process noise while stationary.
  void predict(double dt_s, double yaw_rate_dps, bool stationary);

  /// Compass measurement, eqs. 18-19, with disturbance gating. `time_s` drives the
  /// persistent-rejection timer.
  MeasurementStatus updateCompass(double time_s, double mag_x, double mag_y);

  /// GPS course over ground as a heading measurement (course + 180 deg in reverse).
  MeasurementStatus updateGpsCourse(double course_deg, double speed_mps, bool reverse);

  /// Generic heading measurement, e.g. a matched road's bearing: true heading and its sd.
  MeasurementStatus updateHeading(double heading_deg, double sd_deg);

  /// Starts the heading at a known value (e.g. --start or a warm start).
  void initializeHeading(double heading_deg, double sd_deg);

  bool initialized() const { return initialized_; }
  /// True once the compass calibration is observed well enough to steer the heading.
  bool compassCalibrated() const { return coverage_ok_ && offsetsKnown(); }

  double headingDeg() const;  ///< [0, 360)
  double headingSdDeg() const;
  double gyroBiasDps() const;
  double gyroBiasRateDps2() const;
  double gyroScale() const { return x_(kGyroScale); }
  double magOffX() const { return x_(kMagOffX); }
  double magOffY() const { return x_(kMagOffY); }
  double magAmpX() const { return x_(kMagAmpX); }
  double magAmpY() const { return x_(kMagAmpY); }
  double headingVarianceRad2() const { return P_(kTheta, kTheta); }

  const HeadingVector& state() const { return x_; }
  const HeadingMatrix& covariance() const { return P_; }
  const HeadingCounters& counters() const { return counters_; }
  const HeadingFilterConfig& config() const { return cfg_; }
  void setDeclinationDeg(double d);

  /// Sets the compass calibration (warm start): offsets, semi-axes and their sd.
  void setCompassCalibration(double off_x, double off_y, double amp_x, double amp_y,
                             double offset_sd, double amp_sd);
  /// Forgets the timers of the compass-disturbance logic (the clock jumped); the state and the
  /// calibration are kept.
  void resetClock();
  /// Widens the heading by `sd_deg` (the car may have turned unseen); nothing else changes.
  void widenHeading(double sd_deg);
  /// Sets the gyro bias (warm start).
  void setGyroBias(double bias_dps, double sd_dps);
  /// Sets the gyro scale error e of eq. 4 (warm start); only with estimate_gyro_scale.
  void setGyroScale(double scale_error, double sd);

 private:
  double amplitude() const;
  bool offsetsKnown() const;
  void initializeFromCompass(double mag_x, double mag_y);
  void reopenOffsets();
  void restartCalibration();
  void markSector(double magnetic_heading_rad);
  /// EKF update from the innovation, HP = H P and S = H P H^T + R, computed by the caller
  /// (measurement Jacobians are sparse).
  template <int M>
  void applyUpdate(const Eigen::Matrix<double, M, 1>& innovation,
                   const Eigen::Matrix<double, M, kHeadingStateSize>& HP,
                   const Eigen::Matrix<double, M, M>& S, bool calibration_only);
  /// Update with a direct measurement of one state (H = e_index^T).
  void applyScalarUpdate(int index, double innovation, double r);
  void clampState();
  void propagateRankOne(int row, const HeadingVector& f);

  HeadingFilterConfig cfg_;
  double declination_rad_;
  HeadingVector x_ = HeadingVector::Zero();
  HeadingMatrix P_ = HeadingMatrix::Zero();
  bool initialized_ = false;
  bool compass_seen_ = false;      ///< compass calibration states set from a reading
  bool external_heading_ = false;  ///< a GPS course (or given start) has steered the heading
  bool coverage_ok_ = false;
  std::array<bool, 12> sectors_{};
  int sectors_seen_ = 0;
  CompassDisturbanceDetector disturbance_;
  double gyro_angle_rad_ = 0.0;  ///< integrated bias-corrected rotation, for the detector
  double gyro_angle_at_fusion_rad_ = -1e9;  ///< gyro_angle_rad_ at the last fused reading
  double first_gate_reject_s_ = -1.0;       ///< start of the current run of gate rejections
  int course_rejections_ = 0;               ///< GPS courses rejected in a row
  double last_relearn_s_ = -1.0;            ///< time of the last adopted magnetization change
  HeadingCounters counters_;
};

}  // namespace nav::fusion
