#include "nav/core/plausibility.hpp"

#include <cmath>

namespace nav {

SampleCheck checkGyro(const GyroSample& s, const PlausibilityLimits& lim) {
  if (!std::isfinite(s.time_s) || !std::isfinite(s.yaw_rate_dps)) return SampleCheck::kNotFinite;
  return std::abs(s.yaw_rate_dps) > lim.max_yaw_rate_dps ? SampleCheck::kOutOfRange
                                                         : SampleCheck::kOk;
}

SampleCheck checkCompass(const CompassSample& s) {
  if (!std::isfinite(s.time_s) || !std::isfinite(s.mag_x) || !std::isfinite(s.mag_y)) {
    return SampleCheck::kNotFinite;
  }
  return s.mag_x == 0.0 && s.mag_y == 0.0 ? SampleCheck::kOutOfRange : SampleCheck::kOk;
}

SampleCheck checkSpeed(const SpeedSample& s, const PlausibilityLimits& lim) {
  if (!std::isfinite(s.time_s) || !std::isfinite(s.speed_mps)) return SampleCheck::kNotFinite;
  return s.speed_mps < 0.0 || s.speed_mps > lim.max_speed_mps ? SampleCheck::kOutOfRange
                                                              : SampleCheck::kOk;
}

SampleCheck checkGpsFix(const GpsFix& fix) {
  if (!std::isfinite(fix.time_s) || !std::isfinite(fix.lat_deg) || !std::isfinite(fix.lon_deg)) {
    return SampleCheck::kNotFinite;
  }
  if (std::abs(fix.lat_deg) > 90.0 || std::abs(fix.lon_deg) > 180.0) {
    return SampleCheck::kOutOfRange;
  }
  if (std::abs(fix.lat_deg) < 1e-7 && std::abs(fix.lon_deg) < 1e-7) return SampleCheck::kNullIsland;
  // NaN optional fields mean "not reported"; comparisons with NaN are false.
  if (fix.hdop <= 0.0 || fix.acc_m <= 0.0 || fix.speed_mps < 0.0) return SampleCheck::kBadQuality;
  return SampleCheck::kOk;
}

}  // namespace nav
