#include "nav/core/plausibility.hpp"

#include <cmath>
#include <cstdio>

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
  if (fix.hdop > kMaxHdop || fix.acc_m > kMaxGpsAccuracyM || std::isinf(fix.speed_mps)) {
    return SampleCheck::kBadQuality;
  }
  return SampleCheck::kOk;
}

const char* gpsFixProblem(const GpsFix& fix) {
  thread_local char text[160];
  const auto say = [](const char* fmt, double v) {
    std::snprintf(text, sizeof(text), fmt, v);
    return static_cast<const char*>(text);
  };
  if (!std::isfinite(fix.time_s)) return "time_s is not a finite number";
  if (!std::isfinite(fix.lat_deg) || std::abs(fix.lat_deg) > 90.0) {
    return say("lat_deg %g is not in [-90, 90]", fix.lat_deg);
  }
  if (!std::isfinite(fix.lon_deg) || std::abs(fix.lon_deg) > 180.0) {
    return say("lon_deg %g is not in [-180, 180]", fix.lon_deg);
  }
  if (checkGpsFix(fix) == SampleCheck::kNullIsland) return "lat_deg, lon_deg are 0, 0 (no fix)";
  if (fix.acc_m <= 0.0 || fix.acc_m > kMaxGpsAccuracyM) {
    return say("acc_m %g is not in (0, 10000] m", fix.acc_m);
  }
  if (fix.hdop <= 0.0 || fix.hdop > kMaxHdop) return say("hdop %g is not in (0, 100]", fix.hdop);
  if (fix.speed_mps < 0.0 || std::isinf(fix.speed_mps)) {
    return say("speed_mps %g is not a speed", fix.speed_mps);
  }
  return nullptr;
}

}  // namespace nav
