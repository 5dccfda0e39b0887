#pragma once
/// @file speed_from_fixes.hpp
/// The speed of a car known only from its GPS fixes (no speedometer, no odometer): the fix's
/// own speed over ground when the receiver gives one that its fixes' motion does not
/// contradict (gps_motion_check.hpp: NMEA made from a GPX says 0.00 while the car drives), else
/// the fixes' motion. It stands in for the speed sensor, so that dead reckoning and the
/// heading's start from the GPS motion work for a receiver alone.

#include <cstddef>
#include <optional>

#include "nav/core/samples.hpp"
#include "nav/fusion/gps_motion_check.hpp"

namespace nav::fusion {

class SpeedFromFixes {
 public:
  /// Fixes further apart than this give no speed (a gap, not motion).
  static constexpr double kMaxGapS = 5.0;

  /// The speed at fix `f` in m/s, or nullopt (the first fix, a gap, a fix out of order).
  std::optional<double> at(const GpsFix& f);
  /// Receiver speeds the fixes' motion contradicted (the motion's speed used instead).
  std::size_t contradicted() const { return contradicted_; }

 private:
  std::optional<GpsFix> last_;
  GpsMotionCheck check_;
  std::size_t contradicted_ = 0;
};

}  // namespace nav::fusion
