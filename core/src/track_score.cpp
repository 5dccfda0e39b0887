#include "nav/core/track_score.hpp"

#include <GeographicLib/Geodesic.hpp>

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"

namespace nav {

ErrorStats summarizeErrors(std::vector<double> e) {
  ErrorStats s;
  s.count = e.size();
  if (e.empty()) return s;
  double sum2 = 0.0;
  for (double v : e) sum2 += v * v;
  s.rms = std::sqrt(sum2 / static_cast<double>(e.size()));
  std::sort(e.begin(), e.end());
  auto pct = [&](double p) {
    return e[static_cast<std::size_t>(p * static_cast<double>(e.size() - 1) + 0.5)];
  };
  s.median = pct(0.5);
  s.p95 = pct(0.95);
  s.max = e.back();
  return s;
}

TrackScorer::TrackScorer(double heading_after_s, std::vector<std::pair<double, double>> outages)
    : heading_after_s_(heading_after_s) {
  for (const auto& [a, b] : outages) {
    OutageDrift d;
    d.start_s = a;
    d.end_s = b;
    drifts_.push_back(d);
  }
}

void TrackScorer::addHeading(double time_s, double estimate_deg, double truth_deg) {
  if (!first_time_s_) first_time_s_ = time_s;
  if (!std::isfinite(estimate_deg) || time_s < *first_time_s_ + heading_after_s_) return;
  heading_errors_.push_back(std::abs(wrap180Deg(estimate_deg - truth_deg)));
}

void TrackScorer::addPosition(double time_s, const LatLon& est, const LatLon& truth) {
  if (!first_time_s_) first_time_s_ = time_s;
  const auto& geod = GeographicLib::Geodesic::WGS84();
  double step_m = 0.0;
  if (last_truth_)
    geod.Inverse(last_truth_->lat_deg, last_truth_->lon_deg, truth.lat_deg, truth.lon_deg, step_m);
  last_truth_ = truth;
  if (!std::isfinite(est.lat_deg)) return;
  double err = 0.0;
  geod.Inverse(est.lat_deg, est.lon_deg, truth.lat_deg, truth.lon_deg, err);
  position_errors_.push_back(err);
  for (OutageDrift& d : drifts_) {
    if (time_s < d.start_s || time_s >= d.end_s) continue;
    if (d.samples > 0) d.distance_m += step_m;
    d.end_error_m = err;
    d.worst_error_m = std::max(d.worst_error_m, err);
    ++d.samples;
  }
}

}  // namespace nav
