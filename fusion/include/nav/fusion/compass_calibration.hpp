#pragma once
/// @file compass_calibration.hpp
/// The compass calibration's lifecycle: unseen (no reading yet), learning (the offsets and
/// semi-axes of eqs. 8-11 are being observed as the car turns), calibrated (known well enough to
/// steer the heading). It owns the heading sectors seen while learning, the readings that built
/// the calibration (for the consistency check), and the relearn and recalibrate timers.
///
/// Learning completes only when the calibration is consistent over the readings that built it:
/// each kept reading, predicted through eqs. 18-19 at its own heading (the heading now less the
/// gyro's rotation since), must fit within its uncertainty. A disturbance burst that slipped
/// into the learning fails this check; the aid then refits from the readings that fit.
///
/// Real-time rules: fixed storage, no allocation, no exceptions.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "nav/fusion/nav_state.hpp"

namespace nav::fusion {

struct CompassCalibrationConfig {
  int sectors_required = 7;                 ///< of 12 heading sectors of 30 deg seen learning
  double calibrated_offset_sd_frac = 0.05;  ///< offsets known to this fraction of the field
  /// A second magnetization change sooner than this after one: recalibrate instead.
  double relearn_min_interval_s = 120.0;
  /// Readings all rejected by the gates for this long: the calibration is lost; learn again.
  double recalibrate_after_s = 60.0;
  /// Consistency check: a kept reading whose residual's chi-square (2 dof) exceeds this is an
  /// outlier (99.9 %) ...
  double consistency_chi2 = 13.8;
  /// ... and more than this fraction of outliers fails the check.
  double max_outlier_fraction = 0.05;
  /// The check runs at every fused reading once this many sectors have been seen.
  int check_from_sectors = 3;
};

enum class CompassCalibrationState : std::uint8_t { kUnseen, kLearning, kCalibrated };
/// `unseen`, `learning` or `calibrated` (run --json, TRACK.csv's compass_state).
const char* compassStateName(CompassCalibrationState s);

/// A reading kept for the consistency check.
struct KeptCompassReading {
  double time_s = 0.0;
  Eigen::Vector2d reading = Eigen::Vector2d::Zero();
  double raw_rotation_rad = 0.0;  ///< the filter's rotation mark at the reading
  double elapsed_s = 0.0;
  int sector = 0;
  bool used = false;
};

class CompassCalibration {
 public:
  static constexpr int kSectors = 12;
  static constexpr int kKeptPerSector = 4;

  explicit CompassCalibration(const CompassCalibrationConfig& cfg = {}) : cfg_(cfg) {}

  CompassCalibrationState state() const { return state_; }
  bool calibrated() const { return state_ == CompassCalibrationState::kCalibrated; }
  /// (Re)starts learning: sectors and kept readings forgotten.
  void startLearning();
  /// A calibration restored from an earlier drive counts as calibrated.
  void restoreCalibrated();
  /// A reading fused while learning, at magnetic heading `psi_m_rad`.
  void noteFused(double time_s, double psi_m_rad, const Eigen::Vector2d& reading,
                 double raw_rotation_rad, double elapsed_s);
  int sectorsSeen() const { return sectors_seen_; }
  bool coverageComplete() const { return sectors_seen_ >= cfg_.sectors_required; }
  /// Learning is complete: marks the calibration calibrated at `time_s`.
  void complete(double time_s);
  /// The kept readings (for the consistency check and a refit).
  const std::array<KeptCompassReading, kSectors * kKeptPerSector>& kept() const { return kept_; }
  std::size_t keptCount() const { return kept_count_; }
  /// Drops the kept readings whose flag is set, and the sectors left without a reading.
  void dropKept(const std::array<bool, kSectors * kKeptPerSector>& drop);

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
  std::array<bool, kSectors> sectors_{};
  int sectors_seen_ = 0;
  std::array<KeptCompassReading, kSectors * kKeptPerSector> kept_{};
  std::size_t kept_count_ = 0;
  std::array<int, kSectors> next_slot_{};  ///< round robin within a sector's slots
  std::optional<double> first_reject_s_;   ///< start of the current run of gate rejections
  std::optional<double> last_relearn_s_;   ///< time of the last adopted magnetization change
  std::optional<double> calibrated_at_s_;  ///< first time learning completed
};

/// The sector (0-11, 30 deg each) of a magnetic heading.
int compassSector(double psi_m_rad);

}  // namespace nav::fusion
