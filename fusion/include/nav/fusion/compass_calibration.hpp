#pragma once
/// @file compass_calibration.hpp
/// The compass calibration's lifecycle: unseen (no reading yet), learning (the offsets and
/// semi-axes of eqs. 8-11 are being learned from the readings as the car turns:
/// compass_learner.hpp), calibrated (known well enough for the paper's EKF to go on from), and
/// the timers that decide when a calibration is lost (every reading rejected for a minute) and
/// when a second change of body magnetization comes too soon after the first.
///
/// Real-time rules: fixed storage, no allocation, no exceptions.

#include <cstdint>
#include <optional>
#include "nav/core/settings.hpp"

namespace nav::fusion {

struct CompassCalibrationConfig {
  int sectors_required = 7;  ///< of 12 heading sectors of 30 deg seen learning
  /// Offsets and semi-axes known to this fraction of the field (the learning fit's sd).
  double calibrated_offset_sd_frac = 0.05;
  /// A second magnetization change sooner than this after one: recalibrate instead.
  double relearn_min_interval_s = 120.0;
  /// Readings all rejected by the gates for this long: the calibration is lost; learn again.
  double recalibrate_after_s = 60.0;
  /// At most this fraction of the kept readings outliers of the learning fit (disturbed).
  double max_outlier_fraction = 0.25;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, sectors_required);
    NAV_SETTING(v, calibrated_offset_sd_frac);
    NAV_SETTING(v, relearn_min_interval_s);
    NAV_SETTING(v, recalibrate_after_s);
    NAV_SETTING(v, max_outlier_fraction);
  }
};

enum class CompassCalibrationState : std::uint8_t { kUnseen, kLearning, kCalibrated };
/// `unseen`, `learning` or `calibrated` (run --json, TRACK.csv's compass_state).
const char* compassStateName(CompassCalibrationState s);

class CompassCalibration {
 public:
  explicit CompassCalibration(const CompassCalibrationConfig& cfg = {}) : cfg_(cfg) {}

  CompassCalibrationState state() const { return state_; }
  bool calibrated() const { return state_ == CompassCalibrationState::kCalibrated; }
  /// (Re)starts learning.
  void startLearning();
  /// A calibration restored from an earlier drive counts as calibrated.
  void restoreCalibrated();
  /// Learning is complete: marks the calibration calibrated at `time_s`.
  void complete(double time_s);

  /// A reading rejected by a gate at `time_s`: true when the run of rejections has lasted
  /// recalibrate_after_s (the calibration is lost; the caller restarts learning).
  bool noteRejected(double time_s);
  void noteAccepted() { first_reject_s_.reset(); }
  /// A body-magnetization change now would follow the last one too soon.
  bool relearnTooSoon(double time_s) const;
  void noteRelearn(double time_s) { last_relearn_s_ = time_s; }
  /// The clock jumped: the timers are forgotten, the calibration kept.
  void forgetTimers();

  std::optional<double> calibratedAtS() const { return calibrated_at_s_; }
  const CompassCalibrationConfig& config() const { return cfg_; }

 private:
  CompassCalibrationConfig cfg_;
  CompassCalibrationState state_ = CompassCalibrationState::kUnseen;
  std::optional<double> first_reject_s_;   ///< start of the current run of gate rejections
  std::optional<double> last_relearn_s_;   ///< time of the last adopted magnetization change
  std::optional<double> calibrated_at_s_;  ///< first time learning completed
};

}  // namespace nav::fusion
