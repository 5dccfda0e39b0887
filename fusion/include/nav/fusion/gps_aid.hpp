#pragma once
/// @file gps_aid.hpp
/// What a GPS fix gives the filter: its position (models/gps_position_model.hpp, gated, with
/// the receiver's correlated error modelled), its course over ground as a heading
/// (models/heading_model.hpp) and its speed against the speedometer (models/gps_speed_model.hpp).
/// Through the one coupled filter a fix also corrects the heading, the gyro bias and scale and
/// the odometer scale (their correlation with the position).
///
/// Real-time rules: no allocation, no exceptions, O(1) per fix.

#include <cstddef>
#include <optional>

#include "nav/core/local_frame.hpp"
#include "nav/core/settings.hpp"
#include "nav/fusion/aid_decision.hpp"
#include "nav/fusion/fix_consensus.hpp"
#include "nav/fusion/gps_motion_check.hpp"
#include "nav/fusion/measurement_status.hpp"
#include "nav/fusion/nav_filter.hpp"
#include "nav/gps/fix_quality.hpp"

namespace nav::fusion {

struct GpsCourseConfig {
  bool use = true;
  double min_speed_mps = 5.0;  ///< below this the course is not a heading measurement
  double min_sd_deg = 1.0;     ///< course sd = atan(speed sd / speed), at least this
  double gate_chi2 = 10.8;     ///< 1 dof, 99.9 %
  /// This many courses in a row rejected: the heading (and the compass calibration that
  /// steered it) went wrong. The heading restarts from the course.
  int rejections_to_reset = 5;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, use);
    NAV_SETTING(v, min_speed_mps);
    NAV_SETTING(v, min_sd_deg);
    NAV_SETTING(v, gate_chi2);
    NAV_SETTING(v, rejections_to_reset);
  }
};

struct GpsSpeedConfig {
  bool use = true;             ///< GPS speed calibrates the odometer scale (no odometer only)
  double min_speed_mps = 3.0;  ///< both speeds above this
  double gate_chi2 = 10.8;     ///< 1 dof, 99.9 %

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, use);
    NAV_SETTING(v, min_speed_mps);
    NAV_SETTING(v, gate_chi2);
  }
};

/// A receiver that jumps (multipath, a bad almanac, a spoofer) and stays off for a while: the
/// fixes are all rejected, and after reset_after_rejections in a row the position would
/// follow them. A run of rejections that began with a sudden step away from a dead reckoning
/// that agreed with GPS the fix before is a jump of the receiver, not a drift of the dead
/// reckoning (which drifts smoothly): it is rejected for up to max_hold_s.
struct GpsJumpConfig {
  double min_step_m = 50.0;  ///< the innovation grew by this much between two fixes...
  double max_gap_s = 3.0;    ///< ...no further apart than this
  double max_hold_s = 60.0;  ///< then a reset after all: dead reckoning alone is not trusted longer

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, min_step_m);
    NAV_SETTING(v, max_gap_s);
    NAV_SETTING(v, max_hold_s);
  }
};

struct GpsConfig {
  /// From acc / hdop to a sigma; its speed_sigma_mps is the one GPS speed noise (course sd
  /// and speed measurement).
  gps::FixQualityConfig quality;
  GpsErrorConfig error;             ///< white and correlated parts of the receiver's error
  double gate_chi2 = 13.8;          ///< position, 2 dof, 99.9 %: a fix outside is a multipath jump
  int reset_after_rejections = 10;  ///< this many in a row: dead reckoning was wrong; reset
  double max_age_s = 1.5;           ///< an older fix is stale; a younger late one is moved to now
  GpsCourseConfig course;
  GpsSpeedConfig speed;
  GpsJumpConfig jump;
  FixConsensusConfig consensus;  ///< which fixes agree with the dead reckoning and each other

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, quality);
    NAV_SETTING(v, error);
    NAV_SETTING(v, gate_chi2);
    NAV_SETTING(v, reset_after_rejections);
    NAV_SETTING(v, max_age_s);
    NAV_SETTING(v, course);
    NAV_SETTING(v, speed);
    NAV_SETTING(v, jump);
    NAV_SETTING(v, consensus);
  }
};

struct GpsCounters {
  std::size_t fused = 0;
  std::size_t passed_through = 0;  ///< taken as the position while the heading was unknown
  std::size_t rejected_outlier = 0;
  std::size_t resets = 0;
  std::size_t rejected_jump = 0;  ///< rejected past reset_after_rejections: a receiver jump held
  std::size_t course_fused = 0;
  std::size_t course_rejected = 0;
  std::size_t heading_resets = 0;  ///< heading (re)started from the course
  std::size_t speed_fused = 0;
  std::size_t speed_rejected = 0;
  std::size_t refused_inconsistent = 0;  ///< refused by the consensus of the fixes (a jump)
  std::size_t speed_contradicted = 0;    ///< receiver speeds its fixes' motion contradicted
  std::size_t course_contradicted = 0;   ///< receiver courses its fixes' motion contradicted
  std::size_t repositioned = 0;  ///< the position started again: the fixes before were wrong
};

/// Who steers the heading: nothing yet, the compass alone, or another reference.
enum class HeadingSource : std::uint8_t { kNone, kCompass, kExternal };

class GpsAid {
 public:
  explicit GpsAid(const GpsConfig& cfg) : cfg_(cfg), consensus_(cfg.consensus) {}

  /// A fix at `fix` (local frame, already moved to now if it came late) with its 1-sigma:
  /// refused (not a number), the start of the position (none yet, or no heading to dead
  /// reckon with), or a proposal. Sets `gps_bias_var_m2` to the level the receiver's
  /// correlated error now has (it follows the fixes' sigma): the engine gives it to the filter
  /// (NavFilter::setGpsBiasVariance) before it applies the decision.
  AidDecision<2> proposePosition(double time_s, const EastNorth& fix, const gps::FixSigma& sigma,
                                 const NavFilter& filter, double& gps_bias_var_m2);
  /// The filter's verdict on the last position proposal: nothing more, or, after too many
  /// rejections in a row that are no receiver's jump (GpsJumpConfig), the position started
  /// again at that fix.
  AidDecision<2> afterPositionUpdate(double time_s, const UpdateResult& r, const NavFilter& filter);

  /// The course over ground (deg) at `speed_mps`; + 180 deg in reverse: nothing (too slow, not
  /// a number, off), the start of the heading (none yet, or a compass-only heading the course
  /// contradicts), or a proposal.
  AidDecision<1> proposeCourse(double course_deg, double speed_mps, bool reverse,
                               const NavFilter& filter, HeadingSource source);
  /// The filter's verdict; after too many rejections in a row, the heading restarted from the
  /// course.
  AidDecision<1> afterCourseUpdate(const UpdateResult& r, const NavFilter& filter);

  /// GPS speed against the speedometer's reading at the same instant.
  AidDecision<1> proposeSpeed(double gps_speed_mps, double measured_speed_mps,
                              const NavFilter& filter) const;
  void afterSpeedUpdate(const UpdateResult& r);

  /// The status records of the three measurements a fix gives (aid_decision.hpp).
  AidStatus& positionStatus() { return position_status_; }
  AidStatus& courseStatus() { return course_status_; }
  AidStatus& speedStatus() { return speed_status_; }
  const AidStatus& positionStatus() const { return position_status_; }
  const AidStatus& courseStatus() const { return course_status_; }
  const AidStatus& speedStatus() const { return speed_status_; }

  /// The consensus's verdict on a fix at `fix` (local frame) whose dead-reckoned position is
  /// `dead_reckoned` (the path integrated along the filter's heading, never corrected). With
  /// hindsight verdicts set (setHindsight), theirs instead.
  FixConsensus::Verdict judge(double time_s, const EastNorth& fix, const EastNorth& dead_reckoned,
                              const gps::FixSigma& sigma);
  /// `f` with its speed and course removed where its fixes' motion contradicts them (counted):
  /// what the rest of the engine is given.
  GpsFix screenMotion(const GpsFix& f, const gps::FixSigma& sigma);
  /// A fix the consensus refused: counted.
  AidDecision<2> refuseInconsistent() {
    ++counters_.refused_inconsistent;
    return AidDecision<2>::refuse(MeasurementStatus::kRejectedInconsistent);
  }
  /// The position starts again at the last proposed fix (the ones it was built on were wrong).
  AidDecision<2> restartPosition(const NavFilter& filter);
  /// The dead-reckoned path lost its thread (a time jump, the heading started again).
  void forgetConsensus() { consensus_.reset(); }
  /// Verdicts a replay applies instead of the consensus's (the hindsight of an earlier pass),
  /// sorted by time; null: the consensus decides. Must outlive the aid.
  void setHindsight(const std::vector<FixVerdictSpan>* spans) { hindsight_ = spans; }
  /// Where the consensus keeps its verdicts with hindsight (null: nowhere).
  void setHindsightLog(std::vector<FixVerdictSpan>* log) { consensus_.setHindsightLog(log); }
  void finishConsensus() { consensus_.finish(); }
  const FixConsensus& consensus() const { return consensus_; }

  /// The clock jumped: the fix spacing starts afresh.
  void forgetTimers() {
    last_fix_s_.reset();
    motion_check_.reset();
  }
  const GpsCounters& counters() const { return counters_; }
  const GpsConfig& config() const { return cfg_; }
  /// The white noise variance the last fix was given, m^2.
  double lastWhiteVarianceM2() const { return last_white_var_m2_; }

 private:
  double courseSdRad(double speed_mps) const;

  GpsConfig cfg_;
  GpsCounters counters_;
  std::optional<double> last_fix_s_;
  double last_white_var_m2_ = 0.0;
  int consecutive_rejections_ = 0;
  /// The last fused fix: when, and how far from the prediction it was.
  std::optional<double> last_fused_s_;
  double last_fused_offset_m_ = 0.0;
  /// The current run of rejections: when it began, and whether it began with a jump.
  double rejection_run_start_s_ = 0.0;
  bool rejection_run_is_jump_ = false;
  int course_rejections_ = 0;
  double pending_course_rad_ = 0.0;  ///< the course of the last proposal (for a restart)
  double pending_course_sd_rad_ = 0.0;
  EastNorth pending_fix_;          ///< the fix of the last position proposal (for a restart)
  double pending_offset_m_ = 0.0;  ///< its innovation's length
  AidStatus position_status_, course_status_, speed_status_;
  StateStart start_;  ///< what the last decision to start states starts (it points here)
  bool have_bias_level_ = false;
  FixConsensus consensus_;
  GpsMotionCheck motion_check_;
  const std::vector<FixVerdictSpan>* hindsight_ = nullptr;
  std::size_t hindsight_at_ = 0;  ///< the span the last lookup found (fixes come in time order)
};

}  // namespace nav::fusion
