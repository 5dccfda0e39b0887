#pragma once
/// @file track_score.hpp
/// Scores of an estimated track against ground truth (docs/INTERFACES.md, "Scores"): heading
/// error, position error, dead-reckoning drift over GPS outages, and the consistency of the
/// reported uncertainty (the share of samples whose error is within 1, 2 and 3 sd). For
/// evaluation, not for the real-time path: it keeps every error to take percentiles.

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "nav/core/local_frame.hpp"

namespace nav {

/// RMS, median, 95th percentile and maximum of absolute errors.
struct ErrorStats {
  std::size_t count = 0;
  double rms = 0.0, median = 0.0, p95 = 0.0, max = 0.0;
};
ErrorStats summarizeErrors(std::vector<double> abs_errors);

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

  ErrorStats heading() const { return summarizeErrors(heading_errors_); }
  ErrorStats position() const { return summarizeErrors(position_errors_); }
  const Consistency& headingConsistency() const { return heading_consistency_; }
  const Consistency& positionConsistency() const { return position_consistency_; }
  const std::vector<OutageDrift>& outages() const { return drifts_; }
  /// Truth instants seen, and how many of them had a position estimate.
  std::size_t positionTruths() const { return position_truths_; }
  const ScoringOptions& options() const { return options_; }

 private:
  double since(double time_s);
  ScoringOptions options_;
  std::optional<double> first_time_s_;
  std::optional<double> speed_mps_;
  std::vector<double> heading_errors_;
  std::vector<double> position_errors_;
  Consistency heading_consistency_, position_consistency_;
  std::vector<OutageDrift> drifts_;
  std::optional<LatLon> last_truth_;
  std::size_t position_truths_ = 0;
};

}  // namespace nav
