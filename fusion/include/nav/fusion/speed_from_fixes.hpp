#pragma once
/// @file speed_from_fixes.hpp
/// The speed of a car known only from its GPS fixes (no speedometer, no odometer): the fix's
/// own speed over ground when the receiver gives one, else the geodesic distance from the
/// previous fix over the time between them. It stands in for the speed sensor, so that dead
/// reckoning and the heading's start from the GPS motion work for a receiver alone.

#include <optional>

#include "nav/core/samples.hpp"

namespace nav::fusion {

class SpeedFromFixes {
 public:
  /// Fixes further apart than this give no speed (a gap, not motion).
  static constexpr double kMaxGapS = 5.0;

  /// The speed at fix `f` in m/s, or nullopt (the first fix, a gap, a fix out of order).
  std::optional<double> at(const GpsFix& f);

 private:
  std::optional<GpsFix> last_;
};

}  // namespace nav::fusion
