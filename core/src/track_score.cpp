#include "nav/core/track_score.hpp"

#include <GeographicLib/Geodesic.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nav/core/angles.hpp"

namespace nav {

void Consistency::add(double abs_error, double sd) {
  if (!std::isfinite(abs_error) || !std::isfinite(sd)) return;
  ++count;
  for (std::size_t k = 0; k < within.size(); ++k) {
    if (abs_error <= static_cast<double>(k + 1) * sd) ++within[k];
  }
}

TrackScorer::TrackScorer(const ScoringOptions& options) : options_(options) {
  for (const auto& [a, b] : options_.outages) {
    OutageDrift d;
    d.start_s = a;
    d.end_s = b;
    drifts_.push_back(d);
  }
}

double TrackScorer::since(double time_s) {
  if (!first_time_s_) first_time_s_ = time_s;
  return time_s - *first_time_s_;
}

void TrackScorer::addSpeed(double time_s, double speed_mps) {
  since(time_s);
  speed_mps_ = speed_mps;
}

void TrackScorer::addHeading(double time_s, double est_deg, double sd_deg, double truth_deg) {
  const double t = since(time_s);
  ++heading_truths_;
  last_since_s_ = std::max(last_since_s_, t);
  if (!std::isfinite(est_deg)) {
    ++heading_no_estimate_;
    return;
  }
  if (options_.min_speed_mps > 0.0 && !(speed_mps_ && *speed_mps_ >= options_.min_speed_mps)) {
    ++heading_too_slow_;
    return;
  }
  const double err = std::abs(wrap180Deg(est_deg - truth_deg));
  if (t >= options_.heading_after_s) heading_errors_.add(err);
  if (t >= options_.consistency_after_s) heading_consistency_.add(err, sd_deg);
}

void TrackScorer::addPosition(double time_s, const LatLon& est, double sd_m, const LatLon& truth) {
  const double t = since(time_s);
  ++position_truths_;
  const auto& geod = GeographicLib::Geodesic::WGS84();
  double step_m = 0.0;
  if (last_truth_)
    geod.Inverse(last_truth_->lat_deg, last_truth_->lon_deg, truth.lat_deg, truth.lon_deg, step_m);
  last_truth_ = truth;
  last_since_s_ = std::max(last_since_s_, t);
  if (!std::isfinite(est.lat_deg)) {
    ++position_no_estimate_;
    return;
  }
  double err = 0.0;
  geod.Inverse(est.lat_deg, est.lon_deg, truth.lat_deg, truth.lon_deg, err);
  position_errors_.add(err);
  if (t >= options_.consistency_after_s) position_consistency_.add(err, sd_m);
  for (OutageDrift& d : drifts_) {
    if (time_s < d.start_s || time_s >= d.end_s) continue;
    if (d.samples > 0) d.distance_m += step_m;
    d.end_error_m = err;
    d.worst_error_m = std::max(d.worst_error_m, err);
    ++d.samples;
  }
}

std::string TrackScorer::headingNotScored() const {
  if (heading_errors_.summary().count > 0) return {};
  if (heading_truths_ == 0) return "the drive has no true_heading_deg";
  if (heading_no_estimate_ == heading_truths_)
    return "the track has no heading at the truth's times";
  if (heading_no_estimate_ + heading_too_slow_ == heading_truths_) {
    char buf[128];
    std::snprintf(buf, sizeof(buf), "the speed is below --min-speed-mps %g at every truth instant",
                  options_.min_speed_mps);
    return buf;
  }
  char buf[160];
  std::snprintf(buf, sizeof(buf), "the drive's truth lasts %.1f s, shorter than --score-after %g s",
                last_since_s_, options_.heading_after_s);
  return buf;
}

std::string TrackScorer::positionNotScored() const {
  if (position_errors_.summary().count > 0) return {};
  if (position_truths_ == 0) return "the drive has no true_lat_deg/true_lon_deg";
  return "the track has no position at the truth's times (no GPS fix and no --start)";
}

}  // namespace nav
