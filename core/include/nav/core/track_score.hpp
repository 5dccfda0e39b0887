#pragma once
/// @file track_score.hpp
/// Scores of an estimated track against ground truth (docs/INTERFACES.md, "Scores"): heading
/// error, position error, and dead-reckoning drift over GPS outages. For evaluation, not for
/// the real-time path: it keeps every error to take percentiles.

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

class TrackScorer {
 public:
  /// Heading errors count from `heading_after_s` after the first truth instant.
  TrackScorer(double heading_after_s, std::vector<std::pair<double, double>> outages);

  /// One truth instant with the estimate in force then; any argument may be absent.
  void addHeading(double time_s, double estimate_deg, double truth_deg);
  void addPosition(double time_s, const LatLon& estimate, const LatLon& truth);

  ErrorStats heading() const { return summarizeErrors(heading_errors_); }
  ErrorStats position() const { return summarizeErrors(position_errors_); }
  const std::vector<OutageDrift>& outages() const { return drifts_; }

 private:
  double heading_after_s_;
  std::optional<double> first_time_s_;
  std::vector<double> heading_errors_;
  std::vector<double> position_errors_;
  std::vector<OutageDrift> drifts_;
  std::optional<LatLon> last_truth_;
};

}  // namespace nav
