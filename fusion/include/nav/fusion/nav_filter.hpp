#pragma once
/// @file nav_filter.hpp
/// The coupled navigation EKF: one state (nav_state.hpp), one prediction (process_model.hpp),
/// one update (kalman_update.hpp). The measurement models live in models/; the policies that
/// decide what to fuse (gates, calibration lifecycle, map feedback) live in the aids that
/// propose measurements to it. This class is the maths and the states' lifecycle only.
///
/// Real-time rules: no member function allocates or throws; each costs O(n^2) at most.
/// Not thread-safe: one thread owns a filter.

#include <array>
#include <cstddef>
#include <optional>

#include "nav/fusion/aid_decision.hpp"
#include "nav/fusion/kalman_update.hpp"
#include "nav/fusion/process_model.hpp"

namespace nav::fusion {

class NavFilter {
 public:
  explicit NavFilter(const ProcessConfig& cfg = {});

  /// eq. 17 and the dead reckoning over one gyro step.
  void predict(const MotionStep& step);

  /// Applies a measurement (gated at `gate_chi2`; only the `movable` states are corrected).
  template <int M>
  UpdateResult apply(const Measurement<M>& m, double gate_chi2,
                     StateMask movable = StateMask::all()) {
    // Consider states (course offset) and states not started are never moved.
    const UpdateResult r = kalmanUpdate(x_, P_, m, gate_chi2, movable.without(inactive()));
    if (r.fused()) {
      clampState();
      ++updates_;
      checkHealth(false);
    }
    return r;
  }

  /// Starts (or restarts) states: the one way an aid's decision changes the filter's states
  /// other than by a measurement (aid_decision.hpp; the builders are in state_starts.hpp).
  void start(const StateStart& s);
  /// Starts (or restarts) the heading at `theta_rad` with variance `var_rad2`, uncorrelated.
  void startHeading(double theta_rad, double var_rad2);
  /// Starts the position at (east, north), sd `sd_m` per axis, independent of the GPS error
  /// (a given start); the GPS error states start at their stationary variance.
  void startPosition(double east_m, double north_m, double sd_m);
  /// Stops the compass calibration states (their covariance dropped).
  void deactivateCompass();
  /// Widens as an aid decided (aid_decision.hpp).
  void widen(const Widening& w);
  /// Adds `var` to one state's variance (e.g. a time jump widening the heading).
  void widen(NavIndex i, double var);
  /// The bias was wrong by about sqrt(`var`) over the last `span_s` seconds, more than its model
  /// allowed: adds what such a bias error does, as a random walk over the span, to the bias
  /// (var), the heading (var span^2 / 3) and their covariance (-var span / 2).
  void widenBiasHistory(double var, double span_s);
  /// Adds `var_m2` to the position's variance in every direction.
  void widenPosition(double var_m2);
  /// Shifts the position by (de, dn) metres: a re-centred frame.
  void shiftPosition(double de_m, double dn_m);
  /// Adds `delta_rad` to the heading (the frame's north turned under it; the covariance is
  /// unchanged). Nothing when the heading is not started.
  void turnHeading(double delta_rad);
  /// The correlated GPS error's stationary variance, m^2 (it follows the fixes' sigma).
  void setGpsBiasVariance(double var_m2) { gps_bias_var_m2_ = var_m2; }
  double gpsBiasVariance() const { return gps_bias_var_m2_; }

  bool headingKnown() const { return active_.heading; }
  bool positionKnown() const { return active_.position; }
  bool compassActive() const { return active_.compass; }
  const NavVector& state() const { return x_; }
  const NavMatrix& covariance() const { return P_; }
  const ActiveStates& active() const { return active_; }
  const ProcessConfig& config() const { return cfg_; }
  /// The last prediction's transition and noise (for the smoother).
  const Propagation& lastPropagation() const { return last_; }
  /// Measurement updates applied so far.
  std::size_t updates() const { return updates_; }
  /// Integrated bias- and scale-corrected rotation since the start (unwrapped), rad: each step
  /// corrected with the bias known then.
  double rotationRad() const { return rotation_rad_; }
  /// Where the gyro's clock of raw rotation stands: the measured rate integrated over every
  /// step (standstills included) and the time integrated, for rotationSince().
  struct RotationMark {
    double raw_rad = 0.0;
    double elapsed_s = 0.0;
  };
  RotationMark rotationMark() const { return {raw_rotation_rad_, elapsed_s_}; }
  /// The rotation since `mark` with today's bias and scale: ((raw now - raw then) - b (t now -
  /// t then)) / (1 + e). Unlike differences of rotationRad(), a bias learned later (at a
  /// standstill, say) corrects the whole interval.
  double rotationSince(const RotationMark& mark) const;

  /// Times the state or its covariance was found non-finite or not positive definite and the
  /// broken part was started again (nav_filter_health.cpp); 0 in a healthy run.
  std::size_t recoveries() const { return recoveries_; }
  /// x finite, P finite, symmetric and positive definite over the live states (a Cholesky
  /// factorisation: O(n^3), run by predict() every kFullCheckInterval steps).
  bool covarianceHealthy() const;
  static constexpr std::size_t kFullCheckInterval = 256;

  double headingSdRad() const;
  /// 1-sigma along the longer axis of the horizontal error ellipse, metres.
  double positionSdM() const;

 private:
  StateMask inactive() const;
  void clampState();
  /// O(n) checks (finite, non-negative variances) every call, the full one when `full`; on a
  /// failure, recover().
  void checkHealth(bool full);
  /// Starts again what broke: a state that is not finite goes back to its prior (the heading
  /// and the position stop and restart from the next measurement; the compass calibration is
  /// relearned); the covariance keeps its variances (or the priors) and drops its correlations.
  void recover();
  /// The variances the states start with (zero for those started by a measurement).
  NavVector priorVariances() const;

  ProcessConfig cfg_;
  NavVector x_ = NavVector::Zero();
  NavMatrix P_ = NavMatrix::Zero();
  ActiveStates active_;
  Propagation last_;
  double gps_bias_var_m2_ = 25.0;
  double rotation_rad_ = 0.0;
  double raw_rotation_rad_ = 0.0;
  double elapsed_s_ = 0.0;
  std::size_t updates_ = 0;
  std::size_t recoveries_ = 0;
  std::size_t predicts_ = 0;
};

}  // namespace nav::fusion
