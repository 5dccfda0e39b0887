#include "nav/fusion/gps_motion_check.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {

GpsMotionCheck::Verdict GpsMotionCheck::check(const GpsFix& f, double sd_m) {
  Verdict v;
  // The oldest fix at most max_baseline_s before this one, if at least min_baseline_s: the
  // longest baseline tells the motion best.
  const Past* base = nullptr;
  for (std::size_t k = 0; k < ring_.size(); ++k) {
    const Past& p = ring_.back(k);
    const double dt = f.time_s - p.time_s;
    if (dt > cfg_.max_baseline_s || dt < 0.0) break;
    if (dt >= cfg_.min_baseline_s) base = &p;
  }
  // Fixes come at any rate: keep one in the ring per tenth of the shorter baseline.
  if (ring_.empty() || f.time_s - ring_.back(0).time_s >= 0.1 * cfg_.min_baseline_s ||
      f.time_s < ring_.back(0).time_s) {
    ring_.push({f.time_s, f.lat_deg, f.lon_deg});
  }
  if (!base) return v;
  const double dt = f.time_s - base->time_s;
  double distance = 0.0, azi1 = 0.0, azi2 = 0.0;
  GeographicLib::Geodesic::WGS84().Inverse(base->lat_deg, base->lon_deg, f.lat_deg, f.lon_deg,
                                           distance, azi1, azi2);
  const double motion = distance / dt;
  // Two fixes' independent errors over the baseline, as a speed.
  const double slack = cfg_.sigmas * std::sqrt(2.0) * sd_m / dt;
  v.motion_speed_mps = motion;
  if (std::isfinite(f.speed_mps)) {
    v.speed_contradicted =
        f.speed_mps * cfg_.factor + slack < motion || f.speed_mps > cfg_.factor * motion + slack;
  }
  if (std::isfinite(f.course_deg)) {
    // The direction is known once the car has moved well beyond the fixes' error.
    const bool moving = motion > 2.0 * slack;
    const double gap = std::abs(wrap180Deg(f.course_deg - azi2));
    v.course_contradicted = v.speed_contradicted || (moving && gap > cfg_.max_course_gap_deg);
  }
  return v;
}

}  // namespace nav::fusion
