#pragma once
/// @file track_score.hpp
/// Scores of an estimated track against ground truth (docs/INTERFACES.md, "Scores"): heading
/// error, position error, dead-reckoning drift over GPS outages, and the consistency of the
/// reported uncertainty (the share of samples whose error is within 1, 2 and 3 sd). For
/// evaluation, not for the real-time path; its memory does not grow with the drive
/// (ErrorAccumulator).

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "nav/core/error_stats.hpp"
#include "nav/core/local_frame.hpp"

namespace nav {

/// How often the error was within k reported sd, k = 1, 2, 3.
struct Consistency {
  std::size_t count = 0;                ///< samples with an sd
  std::array<std::size_t, 3> within{};  ///< |error| <= k sd
  /// Share within k sd (k = 1, 2, 3); 0 without samples.
  double fraction(int k) const {
    return count > 0 ? static_cast<double>(within[static_cast<std::size_t>(k - 1)]) /
                           static_cast<double>(count)
                     : 0.0;
  }
  void add(double abs_error, double sd);
};

/// Drift over one GPS outage [start_s, end_s).
struct OutageDrift {
  double start_s = 0.0, end_s = 0.0;
  double distance_m = 0.0;     ///< true distance driven inside
  double end_error_m = 0.0;    ///< horizontal error at the last truth instant inside
  double worst_error_m = 0.0;  ///< worst horizontal error inside
  std::size_t samples = 0;
  /// end error / distance (0 if nothing was driven).
  double driftFraction() const { return distance_m > 0.0 ? end_error_m / distance_m : 0.0; }
};

struct ScoringOptions {
  double heading_after_s = 120.0;  ///< heading errors count from this long after the start
  /// Heading errors count only where the car moves at least this fast (the speed sensor's last
  /// reading): at a standstill the truth's heading may mean little.
  double min_speed_mps = 0.0;
  /// Consistency counts from this long after the start (heading: with min_speed_mps too).
  double consistency_after_s = 30.0;
  std::vector<std::pair<double, double>> outages;  ///< [start, end) seconds of the log's clock
};

class TrackScorer {
 public:
  explicit TrackScorer(const ScoringOptions& options);

  /// The car's measured speed at `time_s` (for min_speed_mps).
  void addSpeed(double time_s, double speed_mps);
  /// One truth instant with the estimate (and its 1-sigma) in force then; NaN when absent.
  void addHeading(double time_s, double estimate_deg, double estimate_sd_deg, double truth_deg);
  void addPosition(double time_s, const LatLon& estimate, double estimate_sd_m,
                   const LatLon& truth);

  ErrorStats heading() const { return heading_errors_.summary(); }
  ErrorStats position() const { return position_errors_.summary(); }
  const Consistency& headingConsistency() const { return heading_consistency_; }
  const Consistency& positionConsistency() const { return position_consistency_; }
  const std::vector<OutageDrift>& outages() const { return drifts_; }
  /// Truth instants seen, and how many of them had a position estimate.
  std::size_t positionTruths() const { return position_truths_; }
  /// Why heading() or position() scored nothing ("the drive has no true_heading_deg", "the
  /// drive lasts 59.9 s, shorter than --score-after 120 s", ...); empty when it scored some.
  /// A figure over no samples is printed as "not scored (why)", never as a perfect 0.
  std::string headingNotScored() const;
  std::string positionNotScored() const;
  const ScoringOptions& options() const { return options_; }

 private:
  double since(double time_s);
  ScoringOptions options_;
  std::optional<double> first_time_s_;
  std::optional<double> speed_mps_;
  ErrorAccumulator heading_errors_;
  ErrorAccumulator position_errors_;
  Consistency heading_consistency_, position_consistency_;
  std::vector<OutageDrift> drifts_;
  std::optional<LatLon> last_truth_;
  std::size_t position_truths_ = 0;
  /// Heading truths seen, and those left out: no estimate, too slow, before heading_after_s.
  std::size_t heading_truths_ = 0, heading_no_estimate_ = 0, heading_too_slow_ = 0;
  std::size_t position_no_estimate_ = 0;
  double last_since_s_ = 0.0;  ///< the last truth instant, from the first
};

}  // namespace nav
