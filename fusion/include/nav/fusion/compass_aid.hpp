#pragma once
/// @file compass_aid.hpp
/// What the compass gives the filter, and when. While the calibration is learned
/// (compass_learner.hpp), the readings are kept and fitted all at once, and the fit is what the
/// filter carries: heading, gyro bias and scale and calibration with the fit's covariance (or
/// the calibration alone, while another reference, GPS, the map or a given start, steers the
/// heading). Once calibrated, each reading is offered to the compass model (eqs. 18-19) after
/// the gates that keep a disturbed field out: the field magnitude against the ellipse, the
/// innovation's chi-square, and the jump detector of compass_disturbance.hpp, which also tells a
/// new body magnetization (the paper's Fig. 2) from a passing disturbance.
///
/// Real-time rules: no allocation, no exceptions, O(1) per reading but for the learning fit
/// (once a second while learning, compass_fit.hpp).

#include <Eigen/Core>
#include <cstddef>
#include <optional>

#include "nav/core/settings.hpp"
#include "nav/fusion/aid_decision.hpp"
#include "nav/fusion/compass_calibration.hpp"
#include "nav/fusion/compass_disturbance.hpp"
#include "nav/fusion/compass_fit.hpp"
#include "nav/fusion/compass_learner.hpp"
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
  /// A newly adopted body magnetization is known to this many reading sigmas.
  double relearned_offset_sd_sigmas = 2.0;
  CompassDriftConfig drift;              ///< slow drift of the calibration (process noise)
  CompassDisturbanceConfig disturbance;  ///< the jump detector
  CompassCalibrationConfig calibration;  ///< the lifecycle
  CompassLearnerConfig learn;            ///< which readings learning keeps, how often it fits
  CompassFitConfig fit;                  ///< the learning fit

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, noise_frac);
    NAV_SETTING(v, initial_offset_sd_frac);
    NAV_SETTING(v, initial_amp_sd_frac);
    NAV_SETTING(v, gate_chi2);
    NAV_SETTING(v, magnitude_gate_frac);
    NAV_SETTING(v, relearned_offset_sd_sigmas);
    NAV_SETTING(v, drift);
    NAV_SETTING(v, disturbance);
    NAV_SETTING(v, calibration);
    NAV_SETTING(v, learn);
    NAV_SETTING(v, fit);
  }
};

struct CompassCounters {
  std::size_t fused = 0;             ///< fused into heading and calibration
  std::size_t calibration_only = 0;  ///< fused into the calibration states only
  std::size_t rejected_gate = 0;
  std::size_t rejected_magnitude = 0;
  std::size_t rejected_disturbance = 0;
  std::size_t held_unobservable = 0;  ///< learning: not kept (no turn since the last kept one)
  std::size_t relearned = 0;          ///< body magnetization changes detected and adopted
  std::size_t recalibrations = 0;     ///< calibration lost and learned again
  std::size_t learning_fits = 0;      ///< fits of the kept readings while learning
  std::size_t refit_outliers = 0;     ///< kept readings the last learning fit took as disturbed
  std::size_t revisions = 0;  ///< a calibrated EKF put back on the watching fit (it had strayed)
};

class CompassAid {
 public:
  CompassAid(const CompassConfig& cfg, double declination_deg);

  /// Gates a reading: refused (not a number, disturbed, off the ellipse), decided by the aid
  /// itself (kept for the learning fit, the heading started, calibration only), or a proposal.
  /// The calibration's lifecycle is the compass's own and changes `filter` through
  /// NavFilter::start (state_starts.hpp) as it decides: the compass states started at the first
  /// reading, the learning fit carried into the filter, a change of body magnetization
  /// adopted, the calibration restarted. `external_heading`: another reference steers the
  /// heading (then an uncalibrated compass only learns). `stopped`: the speed sensor reads zero
  /// (the car cannot have turned: nothing to learn).
  AidDecision<2> propose(double time_s, const Eigen::Vector2d& reading, NavFilter& filter,
                         bool external_heading, bool stopped = false);
  /// The filter's verdict on the last proposal (a calibrated compass): the reading's fate. A
  /// minute of rejections loses the calibration (or puts the EKF on the watching fit).
  AidDecision<2> afterUpdate(double time_s, const UpdateResult& r, NavFilter& filter);
  /// The compass's status record (aid_decision.hpp).
  AidStatus& status() { return status_; }
  const AidStatus& status() const { return status_; }
  /// The heading was restarted from another reference that contradicted the compass: the
  /// calibration is learned again.
  void onHeadingRestart(NavFilter& filter);
  /// A calibration from an earlier drive (warm start).
  void restore(NavFilter& filter, const Eigen::Vector4d& offsets_and_axes, double offset_sd,
               double amp_sd);
  /// The clock jumped: the detector and the timers start afresh; the calibration is kept.
  void forgetTimers();
  /// The gyro's turn over the last step is unknown (a gap, no gyro): learning starts its window
  /// again (the kept readings' headings are no longer known).
  void onTurnUnknown(const NavFilter& filter);

  void setDeclinationDeg(double d);
  double declinationRad() const { return declination_rad_; }
  bool calibrated() const { return calibration_.calibrated(); }
  const CompassCalibration& calibration() const { return calibration_; }
  const CompassLearner& learner() const { return learner_; }
  const CompassCounters& counters() const { return counters_; }
  /// When a reading last steered the heading.
  std::optional<double> lastFusedS() const { return last_fused_s_; }
  const CompassConfig& config() const { return cfg_; }

 private:
  /// What a proposal step decided: a status, and a measurement when there is one to fuse.
  struct Step {
    MeasurementStatus status = MeasurementStatus::kRejectedInvalid;
    std::optional<Proposal<2>> proposal;
  };
  Step decide(double time_s, const Eigen::Vector2d& reading, NavFilter& filter,
              bool external_heading, bool stopped);
  Step start(double time_s, const Eigen::Vector2d& reading, NavFilter& filter);
  /// The jump detector's verdict; a Step to return when it decides the reading's fate.
  std::optional<Step> screenDisturbance(double time_s, const Eigen::Vector2d& reading,
                                        NavFilter& filter, const Proposal<2>& p, bool magnitude_ok);
  /// A reading while learning: kept for the fit, and the fit carried into the filter.
  Step learn(double time_s, const Eigen::Vector2d& reading, NavFilter& filter,
             bool external_heading, bool stopped);
  Step reject(MeasurementStatus why, double time_s, NavFilter& filter);
  /// Learning from the start: the default calibration's priors (and the filter's gyro).
  void startLearning(const NavFilter& filter, const Eigen::Vector4d& calibration, double offset_sd,
                     double amp_sd, bool heading_prior);
  void restartCalibration(NavFilter& filter);
  /// Back to unseen when the filter dropped the calibration states (NavFilter::recover).
  void forgetCalibrationTheFilterDropped(const NavFilter& filter);
  void adoptMagnetizationChange(double time_s, NavFilter& filter);
  /// The learning fit into the filter: all it estimates when it steers the heading, else the
  /// calibration alone. Completes learning when the fit says the calibration is known.
  void adoptFit(double time_s, NavFilter& filter, const CompassFit& fit, bool steer);
  void putFilterOnFit(NavFilter& filter, const CompassFit& fit, bool steer);
  /// A calibrated compass's reading for the watching learner.
  void watch(double time_s, const Eigen::Vector2d& reading, NavFilter& filter);
  /// At a decision of the EKF (a magnetization change adopted, the calibration taken for
  /// lost): the watching fit now, and the EKF put on it when the readings refuse the EKF's
  /// state. True when it did.
  bool reconsider(double time_s, NavFilter& filter);
  double noiseSd(const NavFilter& filter) const;

  CompassConfig cfg_;
  double declination_rad_;
  CompassCalibration calibration_;
  CompassLearner learner_;
  CompassDisturbanceDetector disturbance_;
  CompassCounters counters_;
  std::optional<double> last_fused_s_;
  AidStatus status_;
  double start_amplitude_ = 1.0;  ///< |first reading| of the learning window (the priors' scale)
};

}  // namespace nav::fusion
