#pragma once
/// @file fix_consensus.hpp
/// Which GPS fixes agree with each other, judged against the car's own dead reckoning and
/// decided again at every fix. A fix's offset from the dead-reckoned path (gyro and odometer
/// integrated along the filter's heading, never corrected by a fix) is the receiver's error
/// plus the path's slow drift: it wanders smoothly while the receiver is right, and steps when
/// it jumps (multipath, a cold start's first fixes, a bad almanac). The fixes are cut into
/// segments at the steps: a change from the segment's recent level (the median of its last five
/// offsets) beyond twice the 99th percentile of the changes between consecutive fixes within
/// segments (receivers' errors are heavy-tailed: a city's fixes change by 30 m between fixes
/// one time in a hundred), and never within what the smallest sigma allows. A segment whose
/// first fixes continue an earlier segment of five fixes or more (within half a step of where
/// it ended: the dead-reckoned path drifts little over a jump's length) is at that segment's
/// level, so a jump's return lands on the level the receiver left however its error wandered
/// while away; otherwise a step within a step's size is the receiver's wander (the level of the
/// segment before), and a larger one a new level, the one before plus the step. Segments whose
/// levels lie within a step of each other are one level; the level that covers the most time in the
/// last window_s is the receiver being right. A level the receiver came back from (an excursion) is
/// refused; one it went to and stayed at, or came from, only when it lies twice as far (a city
/// receiver's solution changes by 60 m now and then and stays: not proof the fixes before were
/// wrong).
///
/// Nothing is decided once for all: a level refused while it was younger than the one before
/// it is trusted once it outlasts it (a first fix 30 m off for 15 s is refused after 15 s of
/// good fixes, not absorbed for the rest of the drive), and a step back to the old level joins
/// it again (a 20-s jump is refused as a whole, and the good fixes after it are taken at
/// once). The verdicts with this hindsight are kept for a replay that applies them from the
/// start (FixConsensus::setHindsightLog).
///
/// Real-time rules: fixed storage (a window of fixes and of segments), no exceptions, O(fixes
/// in the window) per fix for the percentile and O(segments^2) for the vote. Only the
/// hindsight log, when one is given, grows.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>
#include "nav/core/settings.hpp"

namespace nav::fusion {

struct FixConsensusConfig {
  bool enabled = true;
  double window_s = 120.0;  ///< fixes and segments older than this leave the vote
  /// A step is a change beyond this many times the 99th percentile of the changes between
  /// consecutive fixes within segments (steps left out: a jump does not widen its own test) ...
  double step_quantile_factor = 2.0;
  /// ... and never within the chi-square (2 dof, 99.9 %) of the smallest sigma a fix is given
  /// (gps.quality.min_sigma_m). Until min_changes changes are in the window, the chi-square of
  /// the fixes' stated white error is the step.
  double step_chi2 = 13.8;
  int min_changes = 50;
  /// A fix this fraction of a step from its segment's recent level opens a new segment, whose
  /// level its first five fixes then settle (a jump is seen at its first fix, a wild fix does
  /// not make one).
  double split_fraction = 0.5;
  /// A level trusted before keeps its trust until another covers this much more of the window
  /// (two levels of equal time are a tie the next fixes settle; switching back and forth would
  /// move the position twice).
  double switch_margin_s = 2.0;
  /// A level the receiver went to and stayed at (or came from), not an excursion it came back
  /// from, is refused only this many steps from the best one.
  double persist_factor = 2.0;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, enabled);
    NAV_SETTING(v, window_s);
    NAV_SETTING(v, step_quantile_factor);
    NAV_SETTING(v, step_chi2);
    NAV_SETTING(v, min_changes);
    NAV_SETTING(v, split_fraction);
    NAV_SETTING(v, switch_margin_s);
    NAV_SETTING(v, persist_factor);
  }
};

/// A span of fixes and the verdict the consensus gave it with its hindsight.
struct FixVerdictSpan {
  double first_s = 0.0, last_s = 0.0;
  bool trusted = true;
};

class FixConsensus {
 public:
  explicit FixConsensus(const FixConsensusConfig& cfg = {}) : cfg_(cfg) {}

  /// What the consensus says of the fix just added.
  struct Verdict {
    bool trusted = true;
    /// The chain trusted now does not hold the segment of the last trusted fix: the fixes
    /// before were wrong (or the receiver moved for good); the position must start again here.
    bool chain_changed = false;
    std::uint32_t segment = 0;  ///< the fix's segment id
  };
  /// A fix at `time_s` whose offset from the dead-reckoned path is `offset_m` (east, north);
  /// `white_sd_m` its stated white error, `min_sd_m` the smallest sigma any fix is given.
  Verdict add(double time_s, const Eigen::Vector2d& offset_m, double white_sd_m, double min_sd_m);
  /// The dead-reckoned path lost its thread (a time jump, a heading restarted): the fixes
  /// before cannot be compared with those after. Their verdicts go to the hindsight log.
  void reset();
  /// Where the verdicts of fixes leave the window (and, at finish(), of those still in it).
  /// Null: none kept.
  void setHindsightLog(std::vector<FixVerdictSpan>* log) { log_ = log; }
  /// The end of the drive: every segment's verdict to the hindsight log.
  void finish();

  /// Fixes whose verdict changed after they were given one (a segment refused, then trusted
  /// or the other way round): a replay with the hindsight verdicts gives a different track.
  std::size_t revisedFixes() const { return revised_fixes_; }
  std::size_t refused() const { return refused_; }
  const FixConsensusConfig& config() const { return cfg_; }

 private:
  static constexpr std::size_t kMaxFixes = 2048;
  static constexpr std::size_t kMaxSegments = 64;
  static constexpr int kLevelFixes = 5;  ///< a segment's level at an end: its last / first five

  struct Fix {
    double time_s;
    Eigen::Vector2d offset;
    bool step;  ///< it started a segment: its change from the fix before is not a fix's scatter
  };
  struct Segment {
    std::uint32_t id = 0;
    double first_s = 0.0, last_s = 0.0;
    std::array<Eigen::Vector2d, kLevelFixes> head{};  ///< its first offsets
    int head_n = 0;
    std::array<Eigen::Vector2d, kLevelFixes> tail{};  ///< its last offsets, a small ring
    std::array<double, kLevelFixes> tail_t{};         ///< and their times
    int tail_n = 0, tail_at = 0;
    std::size_t fixes = 0;
    /// The sum of the steps up to it; the level it stepped from, to refine its own step as its
    /// first fixes come.
    Eigen::Vector2d level = Eigen::Vector2d::Zero(), from_level = Eigen::Vector2d::Zero();
    Eigen::Vector2d from_tail = Eigen::Vector2d::Zero();
    bool trusted = true;     ///< the verdict given last
    bool excursion = false;  ///< seen with the best level before and after it
    Eigen::Vector2d tailLevel() const;
    /// Its recent level carried to `time_s` along its recent trend (a robust line through its
    /// last offsets, not beyond their own span): a dead reckoning whose speed is off (a stuck
    /// sensor before it is found out) makes the offsets drift, not step.
    Eigen::Vector2d tailAt(double time_s) const;
    Eigen::Vector2d headLevel() const;
    Eigen::Vector2d lastOffset() const;
  };

  /// The size of a step now, metres: the step_quantile_factor x 99th percentile of the changes
  /// between consecutive fixes within segments, bounded below by the smallest sigma's
  /// chi-square; the stated white error's until enough changes are in the window.
  double stepM(double white_sd_m, double min_sd_m) const;
  /// The time in the window of the segments within a step of `level`.
  double scoreAt(const Eigen::Vector2d& level, double now_s, double step_m) const;
  /// The level covering the most of the window (the one trusted before within the margin).
  Eigen::Vector2d bestLevel(double now_s, double step_m) const;
  /// The verdict on a segment when `best` is the receiver's right level (marks an excursion).
  bool judgeSegment(Segment& s, const Eigen::Vector2d& best, double step_m) const;
  /// Marks every segment's verdict and counts the fixes whose verdict changed.
  void vote(double now_s, double step_m);
  void dropOld(double now_s);
  void logSegment(const Segment& s);
  Segment& startSegment(double time_s, const Eigen::Vector2d& offset);
  /// The segment's level from its first fixes: a level seen in the window when it lies within a
  /// step of one, else a new one.
  void settleLevel(Segment& s, double step_m);

  FixConsensusConfig cfg_;
  std::array<Fix, kMaxFixes> fixes_{};  ///< a ring, oldest at fix_start_
  std::size_t fix_start_ = 0, fix_count_ = 0;
  std::array<Segment, kMaxSegments> segments_{};  ///< oldest first
  std::size_t segment_count_ = 0;
  std::uint32_t next_id_ = 1;
  std::uint32_t last_trusted_id_ = 0;
  Eigen::Vector2d trusted_level_ = Eigen::Vector2d::Zero();  ///< the level voted for last
  bool have_trusted_level_ = false;
  std::vector<FixVerdictSpan>* log_ = nullptr;
  std::size_t revised_fixes_ = 0;
  std::size_t refused_ = 0;
  mutable std::array<double, kMaxFixes> scratch_{};  ///< for the median (no allocation)
};

}  // namespace nav::fusion
