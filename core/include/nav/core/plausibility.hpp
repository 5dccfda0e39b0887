#pragma once
/// @file plausibility.hpp
/// The one place that decides whether a well-formed measurement is physically plausible.
/// Implausible samples are counted and skipped by the engine and by `navigator inspect`.

#include "nav/core/samples.hpp"
#include "nav/core/settings.hpp"

namespace nav {

/// Limits a plausible sample stays within.
struct PlausibilityLimits {
  double max_yaw_rate_dps = 300.0;  ///< a car does not spin faster
  double max_speed_mps = 100.0;     ///< 360 km/h

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, max_yaw_rate_dps);
    NAV_SETTING(v, max_speed_mps);
  }
};

/// Why a sample was judged implausible, or kOk.
enum class SampleCheck { kOk, kNotFinite, kOutOfRange, kNullIsland, kBadQuality };

SampleCheck checkGyro(const GyroSample& s, const PlausibilityLimits& lim = {});
/// A compass reading of exactly (0, 0) is a dead sensor.
SampleCheck checkCompass(const CompassSample& s);
SampleCheck checkSpeed(const SpeedSample& s, const PlausibilityLimits& lim = {});
/// A fix's accuracy (1 sigma) above this says nothing of where it is (and squares to
/// infinity at absurd values): implausible.
inline constexpr double kMaxGpsAccuracyM = 10000.0;
/// An HDOP above this likewise (NMEA's field ends at 99.99).
inline constexpr double kMaxHdop = 100.0;

/// Latitude outside [-90, 90], longitude outside [-180, 180], the 0,0 fix, an HDOP or accuracy
/// not in (0, kMaxHdop] or (0, kMaxGpsAccuracyM], a negative or infinite speed, or a non-finite
/// time or position are implausible.
SampleCheck checkGpsFix(const GpsFix& fix);
/// Why checkGpsFix() refuses `fix`, naming the field ("acc_m 1e+200 is not in (0, 10000] m");
/// nullptr when it is plausible. The text lives until the next call in this thread.
const char* gpsFixProblem(const GpsFix& fix);

}  // namespace nav
