#pragma once
/// @file plausibility.hpp
/// The one place that decides whether a well-formed measurement is physically plausible.
/// Implausible samples are counted and skipped by the engine and by `navigator inspect`.

#include "nav/core/samples.hpp"

namespace nav {

/// Limits a plausible sample stays within.
struct PlausibilityLimits {
  double max_yaw_rate_dps = 300.0;  ///< a car does not spin faster
  double max_speed_mps = 100.0;     ///< 360 km/h
};

/// Why a sample was judged implausible, or kOk.
enum class SampleCheck { kOk, kNotFinite, kOutOfRange, kNullIsland, kBadQuality };

SampleCheck checkGyro(const GyroSample& s, const PlausibilityLimits& lim = {});
/// A compass reading of exactly (0, 0) is a dead sensor.
SampleCheck checkCompass(const CompassSample& s);
SampleCheck checkSpeed(const SpeedSample& s, const PlausibilityLimits& lim = {});
/// Latitude outside [-90, 90], longitude outside [-180, 180], the 0,0 fix, a non-positive
/// HDOP or accuracy, a negative speed, or a non-finite value are implausible.
SampleCheck checkGpsFix(const GpsFix& fix);

}  // namespace nav
