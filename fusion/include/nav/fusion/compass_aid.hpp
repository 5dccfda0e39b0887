#pragma once
/// @file compass_aid.hpp
/// What the compass gives the filter, and when: each reading is offered to the compass model
/// (eqs. 18-19) after the gates that keep a disturbed field out (the field magnitude against
/// the ellipse, the innovation's chi-square, and the jump detector of compass_disturbance.hpp),
/// with the observability rules of the calibration's lifecycle (compass_calibration.hpp):
/// before the calibration is known, a reading is fused only after the car has turned since the
/// last one, with inflated noise, and only into the calibration states while another reference
/// (GPS, the map, a given start) steers the heading (a Schmidt "consider" update).
///
/// Real-time rules: no allocation, no exceptions, O(1) per reading but for the one-off
/// consistency check and refit when learning completes (O(48) updates).

#include <Eigen/Core>
#include <cstddef>
#include <optional>

#include "nav/fusion/compass_calibration.hpp"
#include "nav/fusion/compass_disturbance.hpp"
#include "nav/fusion/compass_fit.hpp"
#include "nav/fusion/measurement_status.hpp"
#include "nav/fusion/nav_filter.hpp"

namespace nav::fusion {

/// The compass and its calibration. Quantities are fractions of the field amplitude (the
/// ellipse's mean semi-axis), so the filter works in any compass unit.
struct CompassConfig {
  double noise_frac = 0.02;             ///< reading noise, 1-sigma
  double initial_offset_sd_frac = 0.5;  ///< default calibration: no offset, +-50 %
  double initial_amp_sd_frac = 0.3;     ///< default calibration: circle of the first reading
  double gate_chi2 = 13.8;              ///< innovation gate, 2 dof, 99.9 %
  double magnitude_gate_frac = 0.15;    ///< |normalised radius - 1| above this: disturbed
  /// Before calibration, a reading is fused only after the car has turned this far since the
  /// last fused one: readings at one heading carry no calibration information, and fusing them
  /// makes the EKF overconfident (relinearisation with a large covariance).
  double uncalibrated_min_turn_deg = 3.0;
  /// Before calibration the reading noise is taken this many times larger, so that each update
  /// moves the state a little and the linearisation stays valid while P is large.
  double uncalibrated_noise_factor = 5.0;
  /// While learning, readings may not move the gyro's bias and scale (a wrong early calibration
  /// would otherwise become a wrong bias that outlives it) ...
  bool learning_keeps_gyro = true;
  /// ... until this many heading sectors are seen and the offsets known to this fraction.
  int teach_gyro_from_sectors = 3;
  double teach_gyro_offset_sd_frac = 0.2;
  /// A newly adopted body magnetization is known to this many reading sigmas.
  double relearned_offset_sd_sigmas = 2.0;
  CompassDriftConfig drift;              ///< slow drift of the calibration (process noise)
  CompassDisturbanceConfig disturbance;  ///< the jump detector
  CompassCalibrationConfig calibration;  ///< the lifecycle
  CompassFitConfig fit;                  ///< the batch fit of the kept readings while learning
  double fit_interval_s = 1.0;           ///< at most one fit per this long
  /// The EKF is put on the fit when they differ by more than this (chi-square, 6 dof, 99.9 %).
  double fit_gate_chi2 = 22.5;
  /// From this many sectors seen the fit's covariance alone judges the EKF (see strayedFromFit).
  int fit_trusted_from_sectors = 4;
  double fit_sd_inflation = 2.0;  ///< the fit's sds are taken this many times larger
};

struct CompassCounters {
  std::size_t fused = 0;             ///< fused into heading and calibration
  std::size_t calibration_only = 0;  ///< fused into the calibration states only
  std::size_t rejected_gate = 0;
  std::size_t rejected_magnitude = 0;
  std::size_t rejected_disturbance = 0;
  std::size_t held_unobservable = 0;
  std::size_t relearned = 0;             ///< body magnetization changes detected and adopted
  std::size_t recalibrations = 0;        ///< calibration lost and learned again
  std::size_t consistency_failures = 0;  ///< the EKF strayed from the batch fit: put back on it
  std::size_t refit_outliers = 0;        ///< readings the batch fit dropped as disturbed
};

class CompassAid {
 public:
  CompassAid(const CompassConfig& cfg, double declination_deg);

  /// What a proposal step decided: a status, and a measurement when there is one to fuse.
  struct Step {
    MeasurementStatus status = MeasurementStatus::kRejectedInvalid;
    std::optional<Proposal<2>> proposal;
  };

  /// Gates a reading. May start the compass states (first reading), adopt a change of body
  /// magnetization or restart the calibration on `filter`. `external_heading`: another
  /// reference steers the heading (then an uncalibrated compass only learns). `stopped`: the
  /// speed sensor reads zero (the car cannot have turned: nothing to learn).
  Step propose(double time_s, const Eigen::Vector2d& reading, NavFilter& filter,
               bool external_heading, bool stopped = false);
  /// The filter's verdict on the last proposal; completes learning when it may.
  MeasurementStatus record(double time_s, const Eigen::Vector2d& reading, const UpdateResult& r,
                           NavFilter& filter);
  /// The heading was restarted from another reference that contradicted the compass: the
  /// calibration is learned again.
  void onHeadingRestart(NavFilter& filter);
  /// A calibration from an earlier drive (warm start).
  void restore(NavFilter& filter, const Eigen::Vector4d& offsets_and_axes, double offset_sd,
               double amp_sd);
  /// The clock jumped: the detector and the timers start afresh; the calibration is kept.
  void forgetTimers();

  void setDeclinationDeg(double d);
  double declinationRad() const { return declination_rad_; }
  bool calibrated() const { return calibration_.calibrated(); }
  const CompassCalibration& calibration() const { return calibration_; }
  const CompassCounters& counters() const { return counters_; }
  /// When a reading last steered the heading.
  std::optional<double> lastFusedS() const { return last_fused_s_; }
  const CompassConfig& config() const { return cfg_; }

 private:
  Step start(double time_s, const Eigen::Vector2d& reading, NavFilter& filter);
  /// The jump detector's verdict; a Step to return when it decides the reading's fate.
  std::optional<Step> screenDisturbance(double time_s, const Eigen::Vector2d& reading,
                                        NavFilter& filter, const Proposal<2>& p, bool magnitude_ok);
  Step reject(MeasurementStatus why, double time_s, NavFilter& filter);
  void restartCalibration(NavFilter& filter);
  /// Back to unseen when the filter dropped the calibration states (NavFilter::recover).
  void forgetCalibrationTheFilterDropped(const NavFilter& filter);
  void adoptMagnetizationChange(double time_s, NavFilter& filter);
  void completeLearningIfReady(double time_s, NavFilter& filter);
  double noiseSd(const NavFilter& filter) const;
  bool teachesGyro(const NavFilter& filter) const;
  bool strayedFromFit(const NavFilter& filter, const CompassFit& fit) const;
  void adoptFit(NavFilter& filter, const CompassFit& fit);
  bool turnedSinceFusion(const NavFilter& filter) const;

  CompassConfig cfg_;
  double declination_rad_;
  CompassCalibration calibration_;
  CompassDisturbanceDetector disturbance_;
  CompassCounters counters_;
  /// The filter's rotation mark at the last fused reading.
  std::optional<NavFilter::RotationMark> rotation_at_fusion_;
  std::optional<double> last_fused_s_;
  std::optional<double> last_fit_s_;
  bool pending_steer_ = false;  ///< the pending proposal may move the heading
};

}  // namespace nav::fusion
