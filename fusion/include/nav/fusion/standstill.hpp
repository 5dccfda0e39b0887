#pragma once
/// @file standstill.hpp
/// A standstill that cannot lie. The car stands when its speed sensor has read zero for a
/// minimum time *and* its yaw-rate samples are those of a still car: their spread over a window
/// within a few sigmas of the gyro's own noise. Then the window's mean rate is a measurement of
/// the gyro bias (models/zero_rate_model.hpp) with the noise of that mean, gated on its
/// innovation; and the heading is held. A car that rocks, creeps or turns on the spot while the
/// speed sensor reads 0 (many read 0 below 1-2 km/h) shows a spread or a rate the gate refuses:
/// its bias is not reset.
///
/// Real-time rules: running sums, no allocation, no exceptions, O(1) per sample.

#include <cstddef>
#include <optional>

#include "nav/core/settings.hpp"
#include "nav/fusion/aid_decision.hpp"
#include "nav/fusion/measurement_status.hpp"
#include "nav/fusion/nav_filter.hpp"

namespace nav::fusion {

struct StandstillConfig {
  double max_speed_mps = 0.05;   ///< a speed below this reads "stopped"
  double min_stopped_s = 1.0;    ///< stopped this long before a window may count
  double speed_timeout_s = 1.0;  ///< a speed older than this says nothing
  double window_s = 1.0;         ///< one zero-rate measurement per window of this length
  int min_window_samples = 5;
  /// The window's sample sd must be within this many times the gyro's noise per sample.
  double max_spread_sigmas = 3.0;
  double gate_chi2 = 6.63;  ///< zero-rate innovation, 1 dof, 99 %
  /// Two still windows in a row that agree with each other but not with the filter's bias
  /// say the bias moved more than its model allows (a MEMS gyro warming up): the bias is
  /// widened and the window fused, if the implied change is below this (a car turning on the
  /// spot at a steady rate would imply more).
  double max_bias_jump_dps = 0.5;
  /// The longest time a bias is taken to have been wrong for when widened, s.
  double unchecked_span_s = 600.0;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, max_speed_mps);
    NAV_SETTING(v, min_stopped_s);
    NAV_SETTING(v, speed_timeout_s);
    NAV_SETTING(v, window_s);
    NAV_SETTING(v, min_window_samples);
    NAV_SETTING(v, max_spread_sigmas);
    NAV_SETTING(v, gate_chi2);
    NAV_SETTING(v, max_bias_jump_dps);
    NAV_SETTING(v, unchecked_span_s);
  }
};

struct StandstillCounters {
  std::size_t windows = 0;         ///< windows evaluated while stopped
  std::size_t still_windows = 0;   ///< consistent with a still car
  std::size_t moving_windows = 0;  ///< speed zero but the gyro says the car moves (rocks, turns)
  std::size_t zero_rate_fused = 0;
  std::size_t zero_rate_rejected = 0;
  std::size_t bias_widened = 0;  ///< the filter's bias was found overconfident and widened
};

class StandstillDetector {
 public:
  StandstillDetector(const StandstillConfig& cfg, double gyro_noise_dps);

  /// The speed sensor's reading (or an odometer step's mean speed) at `time_s`.
  void addSpeed(double time_s, double speed_mps);
  /// A gyro sample (rad/s, sign applied). Returns a zero-rate proposal when a still window
  /// ends (else nothing).
  AidDecision<1> addGyro(double time_s, double yaw_rate_rad_s, const NavFilter& filter);
  /// The filter's verdict on the last proposal. When the filter's bias looks overconfident
  /// (still windows agree on a bias it is too sure is wrong): its bias history widened
  /// (NavFilter::widenBiasHistory) and the same window offered once more; else nothing.
  AidDecision<1> afterUpdate(double time_s, const UpdateResult& r, const NavFilter& filter);
  /// The car stands: the last window was still and the speed still reads zero.
  bool still(double time_s) const;
  /// The speed reads zero (for at least min_stopped_s or not).
  bool speedZero(double time_s) const;
  /// The speed sensor reads more than zero now.
  bool moving(double time_s) const;
  /// The clock jumped: everything starts afresh.
  void reset();
  const StandstillCounters& counters() const { return counters_; }
  /// The zero-rate measurement's status record (aid_decision.hpp).
  AidStatus& status() { return status_; }
  const AidStatus& status() const { return status_; }

 private:
  void restartWindow(double time_s);

  StandstillConfig cfg_;
  double gyro_noise_rad_s_;
  std::optional<double> speed_time_s_;
  double speed_mps_ = 0.0;
  std::optional<double> stopped_since_s_;
  bool still_ = false;
  std::optional<double> window_start_s_;
  std::size_t n_ = 0;
  double sum_ = 0.0, sum2_ = 0.0;
  double window_mean_ = 0.0, window_sd_ = 0.0;         ///< of the last proposal
  std::optional<std::pair<double, double>> rejected_;  ///< mean and sd of a rejected window
  std::optional<double> last_fused_s_;                 ///< the last fused zero-rate window
  StandstillCounters counters_;
  AidStatus status_;
  Proposal<1> pending_;  ///< the last proposal (offered again after a widening)
};

}  // namespace nav::fusion
